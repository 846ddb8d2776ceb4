// mop::scene: mean shift finds the two well separated blobs.
#include <cstdio>

#include "mop/scene/mean_shift.hpp"

int main() {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 50; ++i) {
    const float d = 0.002f * static_cast<float>(i % 5);
    pts.emplace_back(d, d, 0.0f);
    pts.emplace_back(1.0f + d, d, 0.0f);
  }
  const auto r = mop::scene::meanShift(pts);
  std::printf("scene: %zu modes\n", r.modes.size());
  return r.modes.size() == 2 ? 0 : 1;
}
