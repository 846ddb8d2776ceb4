// mop::core: a pixel back-projected with its depth is the point it came from.
#include <cstdio>

#include "mop/core/camera.hpp"

int main() {
  const mop::PinholeCamera camera({525.0, 525.0, 319.5, 239.5, 640, 480}, {});
  const Eigen::Vector3d p(0.1, -0.05, 1.2);
  const auto px = camera.project(p);
  if (!px) return 1;
  const double err = (camera.backProject(*px, p.z()) - p).norm();
  std::printf("core: round trip error %.3g m\n", err);
  return err < 1e-9 ? 0 : 1;
}
