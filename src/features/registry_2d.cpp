// Registration of the 2D descriptors of sec. 2.4.1 (surf, phog, selfsim, color), Table 2 order.

#include "mop/features/color_histogram.hpp"
#include "mop/features/registry.hpp"

namespace mop::features {

void register2dDescriptors(DescriptorRegistry& registry) {
  registry.add("color", [](const Json& j) {
    const auto o = ColorHistogramOptions::fromJson(j, "color");
    DescriptorInstance d;
    d.name = "color";
    d.modality = Modality::k2D;
    d.options = o.toJson();
    d.global = std::make_shared<ColorHistogram>(o);
    return d;
  });
}

}  // namespace mop::features
