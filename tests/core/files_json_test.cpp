#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"

using namespace mop;
namespace fs = std::filesystem;

TEST(Files, AtomicWriteLeavesNothingOnFailure) {
  TempDir dir;
  const std::string target = dir.path() + "/sub/out.json";
  EXPECT_THROW(writeFileAtomic(target,
                               [](const std::string& tmp) {
                                 std::ofstream(tmp) << "partial";
                                 throw DataError("writer failed half way");
                               }),
               DataError);
  EXPECT_FALSE(fs::exists(target));
  size_t n = 0;
  for (auto& e : fs::recursive_directory_iterator(dir.path()))
    if (e.is_regular_file()) ++n;
  EXPECT_EQ(n, 0u) << "temporary file left behind";
  writeTextAtomic(target, "hello");
  EXPECT_EQ(readTextFile(target), "hello");
}

TEST(Files, MissingFileNamesThePath) {
  try {
    readTextFile("/nonexistent/thing.txt");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), "/nonexistent/thing.txt");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
  TempDir dir;
  EXPECT_THROW(requireFile(dir.path()), IoError);
  EXPECT_NO_THROW(requireDirectory(dir.path()));
}

TEST(Json, CameraRoundTripAndErrors) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  T.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  PinholeCamera cam({500, 510, 300, 200, 640, 480}, {0.1, -0.01, 0, 0, 0}, T);
  TempDir dir;
  const std::string path = dir.path() + "/cam.json";
  writeJsonFile(path, toJson(cam));
  const PinholeCamera back = cameraFromJson(readJsonFile(path), path);
  EXPECT_TRUE(back.intrinsics() == cam.intrinsics());
  EXPECT_TRUE(back.T_camera_in_world().isApprox(T, 1e-12));
  EXPECT_DOUBLE_EQ(back.distortion().k1, 0.1);

  Json j = toJson(cam);
  j["intrinsics"].erase("fy");
  try {
    cameraFromJson(j, "calib.json");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("calib.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'fy'"), std::string::npos);
  }
  Json bad = toJson(cam);
  bad["T_camera_in_world"][0][0] = 2.0;  // not a rotation
  EXPECT_THROW(cameraFromJson(bad, "calib.json"), IoError);
  std::ofstream(dir.path() + "/broken.json") << "{\"a\": ";
  EXPECT_THROW(readJsonFile(dir.path() + "/broken.json"), IoError);
  EXPECT_THROW(rejectUnknownFields(Json{{"colour", 1}}, {"color"}, "set.json"), IoError);
}

// Numbers beyond the requested type are IoErrors naming the file and field, not undefined
// behaviour in the conversion (fuzz/regressions/calibration/int-field-6e120).
TEST(Json, RequireJsonChecksNumberRanges) {
  const Json j = Json::parse(R"({"w": 6.4e120, "h": 640, "f": 2.0, "x": 1.5, "big": 4294967296,
                                 "v": [1, 2e300], "ok": [0.5, -2], "s": "7"})");
  EXPECT_EQ(requireJson<int>(j, "h", "f.json"), 640);
  EXPECT_EQ(requireJson<int>(j, "f", "f.json"), 2);  // an integral float is fine
  EXPECT_THROW(requireJson<int>(j, "w", "f.json"), IoError);
  EXPECT_THROW(requireJson<int>(j, "x", "f.json"), IoError);
  EXPECT_THROW(requireJson<int>(j, "big", "f.json"), IoError);
  EXPECT_EQ(requireJson<std::int64_t>(j, "big", "f.json"), 4294967296LL);
  EXPECT_THROW(requireJson<std::vector<float>>(j, "v", "f.json"), IoError);
  EXPECT_EQ(requireJson<std::vector<double>>(j, "v", "f.json")[1], 2e300);
  EXPECT_EQ(requireJson<std::vector<float>>(j, "ok", "f.json"), (std::vector<float>{0.5f, -2.0f}));
  EXPECT_THROW(requireJson<int>(j, "s", "f.json"), IoError);
  try {
    requireJson<int>(j, "w", "f.json");
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("f.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'w'"), std::string::npos);
  }
}
