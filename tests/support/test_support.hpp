#pragma once
// Helpers shared by the test suites: paths to ../shared, the CLI binary, running it.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "mop/core/error.hpp"

namespace mop::test {

//! ../shared next to the source tree (CI lays it beside the clone).
inline std::string sharedDir() { return MOP_SHARED_DIR; }
inline std::string sharedData(const std::string& rel) { return sharedDir() + "/data/" + rel; }
inline bool haveSharedData() { return std::filesystem::exists(sharedDir() + "/data"); }

//! Skips the current test with a message when ../shared/data is absent.
#define MOP_REQUIRE_SHARED_DATA()                                                                  \
  do {                                                                                             \
    if (!::mop::test::haveSharedData())                                                            \
      GTEST_SKIP() << "../shared/data not found next to the source tree; skipping real-data test"; \
  } while (0)

struct CommandResult {
  int exit_code = -1;
  std::string out;  //!< stdout
  std::string err;  //!< stderr
};

//! Runs `BINARY <args>` (args are passed to /bin/sh, quote as needed) and captures both streams.
inline CommandResult runBinary(const std::string& binary, const std::string& args) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path();
  static int counter = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string out = (dir / ("mop_out_" + tag)).string();
  const std::string err = (dir / ("mop_err_" + tag)).string();
  const std::string cmd = binary + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& p) {
    std::string s;
    if (FILE* f = std::fopen(p.c_str(), "rb")) {
      char buf[4096];
      size_t n;
      while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
      std::fclose(f);
    }
    return s;
  };
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

//! Runs `mop <args>` (the front users run; it executes mop-full for most commands).
inline CommandResult runMop(const std::string& args) { return runBinary(MOP_CLI_PATH, args); }

//! Expects `read()` to refuse its input with an mop::IoError whose message names `file` and
//! holds `needle` (a result reader's refusal names the file and the field).
template <typename Read>
void expectRefusal(Read&& read, const std::string& file, const std::string& needle) {
  try {
    read();
    ADD_FAILURE() << "accepted; expected an error naming " << needle;
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << m;
  }
}

}  // namespace mop::test
