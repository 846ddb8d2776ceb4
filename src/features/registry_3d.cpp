// Registration of the 3D descriptors of sec. 2.4.2 (d2, shape_index, sc3d, depth_buffer).
// Owned by the 3D descriptor work: each descriptor adds one `registry.add(...)` here, in the
// order of Table 2, exactly like registry_2d.cpp does for the 2D ones.

#include "mop/features/registry.hpp"

namespace mop::features {

void register3dDescriptors(DescriptorRegistry& /*registry*/) {}

}  // namespace mop::features
