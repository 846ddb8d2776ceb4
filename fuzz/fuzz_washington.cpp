// Washington RGB-D Object Dataset folders (<cat>/<cat>_<n>/<stem>_crop.png, _depthcrop.png,
// _maskcrop.png, _loc.txt) as a bundle. mop::io::WashingtonDataset: `mop info`, `mop features`.
#include "fuzz_support.hpp"
#include "mop/io/washington.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dir = mop::fuzz::inputAsBundle(data, size);
  mop::fuzz::expectCleanRejection([&] {
    const mop::io::WashingtonDataset ds(dir);
    int n = 0;
    for (const auto& k : ds.frames()) {
      if (++n > 4) break;
      mop::fuzz::expectCleanRejection([&] {
        const mop::RgbdFrame f = ds.readFrame(k);
        if (f.color.size() != f.depth.size()) __builtin_trap();
      });
    }
  });
  return 0;
}
