// mop::classify: the dissertation's MPI-IPA class mapping (sec. 2.6.1) merges forks into
// silverware and leaves phones out.
#include <cstdio>

#include "mop/classify/protocol.hpp"

int main() {
  const auto m = mop::classify::ClassMapping::thesisMpiIpa();
  std::printf("classify: forks -> %s, phones -> '%s'\n", m.apply("forks").c_str(),
              m.apply("phones").c_str());
  return m.apply("forks") == "silverware" && m.apply("phones").empty() ? 0 : 1;
}
