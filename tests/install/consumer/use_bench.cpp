// mop::bench: the speed harnesses' options validate and name the wrong field.
#include <cstdio>
#include <string>

#include "mop/bench/feature_benchmark.hpp"
#include "mop/core/error.hpp"

int main() {
  mop::features::FeatureBenchmarkOptions o;
  o.validate();
  o.repetitions = 0;
  try {
    o.validate();
  } catch (const mop::InvalidArgument& e) {
    std::printf("bench: %s\n", e.what());
    return std::string(e.what()).find("repetitions") != std::string::npos ? 0 : 1;
  }
  return 1;
}
