// ToF/colour calibration JSON (mop::io::readTofColorCalibration): `mop fuse`, mop datasets.
#include "fuzz_support.hpp"
#include "mop/io/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = mop::fuzz::inputAsFile("calibration.json", data, size);
  mop::fuzz::expectCleanRejection([&] { (void)mop::io::readTofColorCalibration(path); });
  return 0;
}
