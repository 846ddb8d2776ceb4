// mop::fusion: options validate and name the wrong field.
#include <cstdio>
#include <string>

#include "mop/core/error.hpp"
#include "mop/fusion/tof_to_color.hpp"

int main() {
  mop::fusion::TofToColorOptions o;
  o.validate();
  o.upsample_factor = 0;
  try {
    o.validate();
  } catch (const mop::InvalidArgument& e) {
    std::printf("fusion: %s\n", e.what());
    return std::string(e.what()).find("upsample_factor") != std::string::npos ? 0 : 1;
  }
  return 1;
}
