// Kinect frames (PCL's recorder): frame_depth.tiff (16-bit), frame_rgb.tiff, frame.xml, as a
// bundle (fuzz_support.hpp). mop::io::readKinectFrame and readKinectIntrinsics: `mop info`,
// `mop scene`, `mop fuse`, `mop experiment categorization --real`.
#include "fuzz_support.hpp"
#include "mop/io/kinect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dir = mop::fuzz::inputAsBundle(data, size);
  mop::fuzz::expectCleanRejection([&] {
    const mop::RgbdFrame f = mop::io::readKinectFrame(dir + "/frame_depth.tiff");
    if (f.color.size() != f.depth.size() || f.color.type() != CV_8UC3 || f.depth.type() != CV_32FC1)
      __builtin_trap();
  });
  mop::fuzz::expectCleanRejection([&] { (void)mop::io::readKinectIntrinsics(dir + "/frame.xml"); });
  return 0;
}
