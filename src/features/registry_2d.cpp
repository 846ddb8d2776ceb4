// Registration of the 2D descriptors of sec. 2.4.1 (surf, phog, selfsim, color), Table 2 order.

#include "mop/features/color_histogram.hpp"
#include "mop/features/phog.hpp"
#include "mop/features/registry.hpp"
#include "mop/features/self_similarity.hpp"
#include "mop/features/surf.hpp"

namespace mop::features {

namespace {
template <typename Options, typename Impl, bool kLocal>
DescriptorFactory factory(const char* name) {
  return [name](const Json& j) {
    const Options o = Options::fromJson(j, name);
    DescriptorInstance d;
    d.name = name;
    d.modality = Modality::k2D;
    d.options = o.toJson();
    if constexpr (kLocal) {
      d.local = std::make_shared<Impl>(o);
    } else {
      d.global = std::make_shared<Impl>(o);
    }
    return d;
  };
}
}  // namespace

void register2dDescriptors(DescriptorRegistry& registry) {
  registry.add("surf", factory<SurfOptions, Surf, true>("surf"));
  registry.add("phog", factory<PhogOptions, Phog, false>("phog"));
  registry.add("selfsim", factory<SelfSimilarityOptions, SelfSimilarity, true>("selfsim"));
  registry.add("color", factory<ColorHistogramOptions, ColorHistogram, false>("color"));
}

}  // namespace mop::features
