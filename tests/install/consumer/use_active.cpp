// mop::active: the angle between the poles of the view sphere is pi.
#include <cmath>
#include <cstdio>

#include "mop/active/view_sphere.hpp"

int main() {
  const mop::active::Viewpoint north{0.0, 0.0}, south{mop::active::kPi, 0.0};
  const double a = mop::active::angleBetween(north, south);
  std::printf("active: %.6f rad\n", a);
  return std::abs(a - mop::active::kPi) < 1e-9 ? 0 : 1;
}
