// Model files written by `mop train` (mop::classify::loadModel): `mop classify`, `mop info`.
#include "fuzz_support.hpp"
#include "mop/classify/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = mop::fuzz::inputAsFile("model.mopm", data, size);
  mop::fuzz::expectCleanRejection([&] {
    if (!mop::classify::looksLikeModel(path)) return;
    (void)mop::classify::modelInfo(mop::classify::loadModel(path));
  });
  return 0;
}
