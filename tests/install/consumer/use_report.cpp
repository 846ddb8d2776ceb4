// mop::report: an empty folder holds no experiment output, which is an error naming it.
#include <cstdio>
#include <filesystem>
#include <string>

#include "mop/core/error.hpp"
#include "mop/report/report.hpp"

int main() {
  const auto dir = std::filesystem::temp_directory_path() / "mop_use_report_empty";
  std::filesystem::create_directories(dir);
  try {
    mop::report::collectReport(dir.string());
  } catch (const mop::DataError& e) {
    std::printf("report: %s\n", e.what());
    return std::string(e.what()).find(dir.string()) != std::string::npos ? 0 : 1;
  }
  return 1;
}
