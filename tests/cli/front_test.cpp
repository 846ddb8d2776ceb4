// The `mop` front (apps/mop/front.cpp) against mop-full: the same stdout, stderr and exit
// status for --help, every command's --help, `mop info` on every kind and on bad input; and the
// front does not depend on the libraries that made `mop` slow to start (issue 18).

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "cli_fixtures.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "test_support.hpp"

using namespace mop;
namespace fs = std::filesystem;

namespace {

//! Both binaries on ARGS: identical streams and exit status; returns the result.
test::CommandResult expectSame(const std::string& args) {
  const test::CommandResult front = test::runBinary(MOP_CLI_PATH, args);
  const test::CommandResult full = test::runBinary(MOP_CLI_FULL_PATH, args);
  EXPECT_EQ(front.exit_code, full.exit_code) << args;
  EXPECT_EQ(front.out, full.out) << args;
  EXPECT_EQ(front.err, full.err) << args;
  return front;
}

//! The subcommand names listed under "Subcommands:" in a --help text.
std::vector<std::string> subcommandsOf(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool in_list = false;
  const std::regex row(R"(^  ([a-z][a-z0-9-]*)\s)");
  while (std::getline(in, line)) {
    if (line == "Subcommands:") in_list = true;
    std::smatch m;
    if (in_list && std::regex_search(line, m, row)) names.push_back(m[1]);
  }
  return names;
}

std::string shellQuote(const std::string& s) { return "'" + s + "'"; }

std::string run(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

//! File names of every shared library BINARY needs, transitively, from the NEEDED entries of
//! `readelf -d` (resolved in the RUNPATH/RPATH entries and the system library directories).
std::set<std::string> neededClosure(const std::string& binary) {
  const std::vector<std::string> system_dirs = {
      "/lib/x86_64-linux-gnu", "/usr/lib/x86_64-linux-gnu", "/lib", "/usr/lib", "/usr/local/lib"};
  const std::regex needed(R"(\(NEEDED\)\s+Shared library: \[([^\]]+)\])");
  const std::regex runpath(R"(\((?:RUNPATH|RPATH)\)\s+Library r(?:un)?path: \[([^\]]+)\])");
  std::set<std::string> seen;
  std::vector<std::string> todo = {binary};
  while (!todo.empty()) {
    const std::string file = todo.back();
    todo.pop_back();
    const std::string dyn = run("readelf -d " + shellQuote(file) + " 2>/dev/null");
    std::vector<std::string> dirs;
    for (std::sregex_iterator it(dyn.begin(), dyn.end(), runpath), end; it != end; ++it) {
      std::stringstream ss((*it)[1].str());
      std::string d;
      while (std::getline(ss, d, ':')) dirs.push_back(d);
    }
    dirs.insert(dirs.end(), system_dirs.begin(), system_dirs.end());
    for (std::sregex_iterator it(dyn.begin(), dyn.end(), needed), end; it != end; ++it) {
      const std::string name = (*it)[1];
      if (!seen.insert(name).second) continue;
      for (const auto& d : dirs) {
        std::error_code ec;
        if (fs::exists(fs::path(d) / name, ec)) {
          todo.push_back((fs::path(d) / name).string());
          break;
        }
      }
    }
  }
  return seen;
}

bool hasLibrary(const std::set<std::string>& libs, const std::string& stem) {
  for (const auto& l : libs)
    if (l.rfind(stem + ".so", 0) == 0 || l.rfind(stem + "-", 0) == 0) return true;
  return false;
}

// The libraries that cost mop's start-up (docs/architecture.md): OpenCV's codecs (GDAL and
// ~130 more), PCL's algorithms (libpcl_features, libpcl_segmentation, ...), the renderer, the
// learners, SQLite.
const std::vector<std::string> kHeavy = {"libopencv_imgcodecs",
                                         "libgdal",
                                         "libopencv_features2d",
                                         "libopencv_ml",
                                         "libopencv_calib3d",
                                         "libpcl_features",
                                         "libpcl_segmentation",
                                         "libpcl_filters",
                                         "libpcl_search",
                                         "libpcl_kdtree",
                                         "libpcl_sample_consensus",
                                         "libpcl_ml",
                                         "libEGL",
                                         "libassimp",
                                         "libsqlite3"};

}  // namespace

TEST(CliFront, HelpAndVersionAreMopFulls) {
  const test::CommandResult help = expectSame("--help");
  EXPECT_EQ(help.exit_code, 0);
  const std::vector<std::string> commands = subcommandsOf(help.out);
  EXPECT_GE(commands.size(), 13u) << help.out;
  for (const auto& c : commands) {
    const test::CommandResult sub = expectSame(c + " --help");
    EXPECT_EQ(sub.exit_code, 0) << c;
    for (const auto& s : subcommandsOf(sub.out)) expectSame(c + " " + s + " --help");
  }
  expectSame("-h");
  expectSame("--version");
  expectSame("-q --help");
  expectSame("");             // a subcommand is required: exit 2
  expectSame("no-such-cmd");  // exit 2
  expectSame("info");         // PATH is required: exit 2
  expectSame("info --help");
  expectSame("info --bogus x");
}

TEST(CliFront, InfoOnEveryKindIsMopFulls) {
  TempDir tmp;
  // Clouds: a small ASCII cloud, and a directory of clouds.
  fs::create_directories(tmp.path() + "/clouds");
  const std::string pcd = tmp.path() + "/clouds/one.pcd";
  writeTextAtomic(pcd,
                  "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
                  "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 7\nnan nan nan 0\n");
  // A mop dataset and a Washington RGB-D layout.
  const io::DatasetInfo info = test::tinyEyeDatasetInfo("front");
  {
    io::DatasetWriter w(tmp.path() + "/ds", info);
    io::ViewRecord v;
    v.key = {"cup", "cup_1", 0};
    v.color["eye"] = cv::Mat(12, 16, CV_8UC3, cv::Scalar(1, 2, 3));
    w.writeView(v);
  }
  const fs::path inst = fs::path(tmp.path()) / "w/rgbd-dataset/food_can/food_can_2";
  fs::create_directories(inst);
  const std::string stem = (inst / "food_can_2_1_1").string();
  cv::imwrite(stem + "_crop.png", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite(stem + "_depthcrop.png", cv::Mat(8, 8, CV_16UC1, cv::Scalar(700)));
  std::ofstream(stem + "_loc.txt") << "10,20";
  // Files that look like a model and an object memory but are not whole (mop-full's errors).
  {
    std::ofstream m(tmp.path() + "/bad.model", std::ios::binary);
    const std::uint64_t n = 9;
    m.write(reinterpret_cast<const char*>(&n), sizeof n);
    m << "mop-model";
  }
  writeTextAtomic(tmp.path() + "/bad.sqlite", std::string("SQLite format 3\0garbage", 23));
  writeTextAtomic(tmp.path() + "/memory.json", "{\"format\": \"mop-object-memory\"}");
  writeTextAtomic(tmp.path() + "/notes.txt", "hello");
  fs::create_directories(tmp.path() + "/layout/a/b");

  std::vector<std::string> paths = {pcd,
                                    tmp.path() + "/clouds",
                                    tmp.path() + "/ds",
                                    tmp.path() + "/ds/dataset.json",
                                    tmp.path() + "/w",
                                    tmp.path() + "/bad.model",
                                    tmp.path() + "/bad.sqlite",
                                    tmp.path() + "/memory.json",
                                    tmp.path() + "/notes.txt",
                                    tmp.path() + "/layout",
                                    tmp.path() + "/missing.pcd"};
  if (test::haveSharedData()) {
    paths.push_back(test::sharedData("mosd/learn/learn0.pcd"));
    paths.push_back(test::sharedData("mosd/learn"));
    paths.push_back(test::sharedData("kinect-frames/frame_20121214T142255.814212_depth.tiff"));
    paths.push_back(test::sharedData("kinect-frames/frame_20121214T142255.814212.xml"));
  }
  for (const auto& p : paths) {
    expectSame("info " + shellQuote(p));
    expectSame("info --json " + shellQuote(p));
  }
  EXPECT_EQ(expectSame("info --json " + shellQuote(pcd)).exit_code, 0);
  const test::CommandResult missing = expectSame("info " + shellQuote(tmp.path() + "/missing.pcd"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find(tmp.path() + "/missing.pcd"), std::string::npos) << missing.err;
  // Several paths: light then heavy (the front hands the whole command over), light then bad.
  expectSame("-q info --json " + shellQuote(pcd) + " " + shellQuote(tmp.path() + "/ds"));
  expectSame("info " + shellQuote(pcd) + " " + shellQuote(tmp.path() + "/w"));
  expectSame("info " + shellQuote(pcd) + " " + shellQuote(tmp.path() + "/notes.txt"));
}

TEST(CliFront, DoesNotLoadTheHeavyLibraries) {
  const std::set<std::string> front = neededClosure(MOP_CLI_PATH);
  const std::set<std::string> full = neededClosure(MOP_CLI_FULL_PATH);
  // The check sees what it is meant to see: mop-full needs them.
  ASSERT_TRUE(hasLibrary(full, "libopencv_imgcodecs"));
  ASSERT_TRUE(hasLibrary(full, "libpcl_features"));
  for (const auto& lib : kHeavy) EXPECT_FALSE(hasLibrary(front, lib)) << lib;
  // What the front does load: PCL's PCD reader (mop::io's readPcd/summarizePcd).
  EXPECT_TRUE(hasLibrary(front, "libpcl_io"));
  EXPECT_LT(front.size(), full.size() / 2) << front.size() << " vs " << full.size();
}
