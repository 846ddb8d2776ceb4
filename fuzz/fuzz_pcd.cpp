// PCD clouds through mop's reader (mop::io::readPcd, summarizePcd): `mop info`, `mop scene`,
// `mop eval-seg`, `mop experiment segmentation` read clouds only through these.
#include "fuzz_support.hpp"
#include "mop/io/pcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = mop::fuzz::inputAsFile("cloud.pcd", data, size);
  mop::fuzz::expectCleanRejection([&] {
    const auto c = mop::io::readPcd(path);
    if (c.cloud->size() != static_cast<std::size_t>(c.cloud->width) * c.cloud->height)
      __builtin_trap();
    if (c.hasLabels() && c.labels.size() != c.cloud->size()) __builtin_trap();
  });
  mop::fuzz::expectCleanRejection([&] { (void)mop::io::summarizePcd(path); });
  return 0;
}
