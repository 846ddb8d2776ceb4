// mop-object-set JSON (set.json) with the mesh files (assimp) and textures it references, as a
// bundle. mop::sim::loadObjectSet: `mop synth … --set`, `mop experiment active --set`.
#include "fuzz_support.hpp"
#include "mop/sim/object_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dir = mop::fuzz::inputAsBundle(data, size);
  mop::fuzz::expectCleanRejection([&] { (void)mop::sim::loadObjectSet(dir + "/set.json"); });
  return 0;
}
