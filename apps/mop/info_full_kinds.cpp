// The `mop info` describers of mop-full that read images (Kinect frames, mop datasets); the
// front (front.cpp) hands these kinds to mop-full. Matchers and the light kinds: cmd_info.cpp.

#include "info_kinds.hpp"
#include "mop/io/describe.hpp"

namespace mop::cli {

Json describeKinectFrame(const std::string& path) { return io::describeKinectFrame(path); }
Json describeMopDataset(const std::string& path) { return io::describeMopDataset(path); }

}  // namespace mop::cli
