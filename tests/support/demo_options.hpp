#pragma once
// An options struct with one described field of each kind mop/core/options.hpp handles (int and
// double with ranges, bool, string with choices, enumeration, size_t with a lower bound, vector)
// and one field left undescribed: the fixture of tests/core/options_test.cpp and
// tests/cli/options_bind_test.cpp.

#include <cstddef>
#include <string>
#include <vector>

#include "mop/core/options.hpp"

namespace mop::test {

enum class Shape { kBox, kCylinder };

struct DemoOptions {
  int views = 36;
  double scale = 1.0;
  bool mono = false;
  std::string world = "box";
  Shape shape = Shape::kCylinder;
  std::size_t samples = 200;
  std::vector<double> offsets{0, 30};
  int not_described = 7;

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.views, field("-n,--views", "views per object").range(1, 3600));
    v(o.scale, field("--scale", "image size factor").range(0.02, 4.0));
    v(o.mono, field("--mono", "no stereo"));
    v(o.world, field("--world", "box or sim").oneOf({"box", "sim"}));
    v(o.shape, field("--shape", "box or cylinder"),
      options::Names<Shape>{{"box", Shape::kBox}, {"cylinder", Shape::kCylinder}});
    v(o.samples, field("--samples", "training samples").atLeast(100));
    v(o.offsets, field("--offsets", "grasp rotations [deg]"));
  }
};

}  // namespace mop::test
