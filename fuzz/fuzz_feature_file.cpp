// Feature files written by `mop features` (mop::features::FeatureFile::load, readHeader):
// `mop train`, `mop info`, `mop experiment categorization`.
#include "fuzz_support.hpp"
#include "mop/features/feature_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = mop::fuzz::inputAsFile("features.mopf", data, size);
  mop::fuzz::expectCleanRejection([&] { (void)mop::features::FeatureFile::load(path); });
  mop::fuzz::expectCleanRejection([&] { (void)mop::features::FeatureFile::readHeader(path); });
  return 0;
}
