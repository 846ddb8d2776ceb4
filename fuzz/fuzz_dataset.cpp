// mop datasets: dataset.json and the views (view.json, colour/depth/mask PNGs) as a bundle.
// mop::io::DatasetReader: `mop info`, `mop features`, `mop fuse`, `mop experiment …`.
#include "fuzz_support.hpp"
#include "mop/io/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dir = mop::fuzz::inputAsBundle(data, size);
  mop::fuzz::expectCleanRejection([&] {
    const mop::io::DatasetReader r(dir);
    int n = 0;
    for (const auto& k : r.views()) {
      if (++n > 4) break;
      mop::fuzz::expectCleanRejection([&] {
        const mop::io::ViewRecord v = r.readView(k);
        for (const auto& [sensor, m] : v.color) (void)v.camera(r.info(), sensor);
      });
    }
  });
  return 0;
}
