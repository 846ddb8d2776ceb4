#pragma once
// Fixtures shared by the CLI tests (tests/cli/*_test.cpp).

#include <string>

#include "mop/io/dataset.hpp"

namespace mop::test {

//! A dataset index with one 16×12 colour sensor "eye" (rig "inhand"), for small DatasetWriter
//! fixtures.
inline io::DatasetInfo tinyEyeDatasetInfo(const std::string& name) {
  io::DatasetInfo info;
  info.name = name;
  info.rig = "inhand";
  io::SensorSpec eye;
  eye.camera = PinholeCamera({50, 50, 7.5, 5.5, 16, 12});
  info.sensors["eye"] = eye;
  return info;
}

}  // namespace mop::test
