// Registration of the 3D descriptors of sec. 2.4.2 (d2, shape_index, sc3d, depth_buffer), in the
// order of Table 2.

#include "mop/features/d2_shape_distribution.hpp"
#include "mop/features/depth_buffer.hpp"
#include "mop/features/registry.hpp"
#include "mop/features/shape_context_3d.hpp"
#include "mop/features/shape_index_histogram.hpp"

namespace mop::features {

namespace {

template <typename Options, typename Global>
void addGlobal(DescriptorRegistry& registry, const std::string& name) {
  registry.add(name, [name](const Json& j) {
    const Options o = Options::fromJson(j, name);
    DescriptorInstance d;
    d.name = name;
    d.modality = Modality::k3D;
    d.options = o.toJson();
    d.global = std::make_shared<Global>(o);
    return d;
  });
}

}  // namespace

void register3dDescriptors(DescriptorRegistry& registry) {
  addGlobal<D2Options, D2ShapeDistribution>(registry, "d2");
  addGlobal<ShapeIndexOptions, ShapeIndexHistogram>(registry, "shape_index");
  registry.add("sc3d", [](const Json& j) {
    const ShapeContext3DOptions o = ShapeContext3DOptions::fromJson(j, "sc3d");
    DescriptorInstance d;
    d.name = "sc3d";
    d.modality = Modality::k3D;
    d.options = o.toJson();
    d.local = std::make_shared<ShapeContext3D>(o);
    return d;
  });
  addGlobal<DepthBufferOptions, DepthBuffer>(registry, "depth_buffer");
}

}  // namespace mop::features
