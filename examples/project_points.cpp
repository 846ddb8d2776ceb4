// Projects a few 3D points with a calibrated camera and back-projects them with their depth:
// the smallest use of mop's public API (mop::core).
#include <cstdio>

#include "mop/core/camera.hpp"
#include "mop/core/version.hpp"

int main() {
  const mop::PinholeCamera camera({525.0, 525.0, 319.5, 239.5, 640, 480},
                                  {-0.05, 0.01, 0.0, 0.0, 0.0});
  std::printf("mop %s\n", mop::versionString());
  int failures = 0;
  for (double x : {-0.2, 0.0, 0.3}) {
    const Eigen::Vector3d p_in_camera(x, 0.1, 1.5);
    const auto pixel = camera.project(p_in_camera);
    if (!pixel) return 1;
    const Eigen::Vector3d back = camera.backProject(*pixel, p_in_camera.z());
    std::printf("(%.2f, %.2f, %.2f) -> pixel (%.3f, %.3f) -> (%.2f, %.2f, %.2f)\n", p_in_camera.x(),
                p_in_camera.y(), p_in_camera.z(), pixel->x(), pixel->y(), back.x(), back.y(),
                back.z());
    if ((back - p_in_camera).norm() > 1e-9) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
