// io::readSceneInput: a PCD cloud or a Kinect frame named by any of its files or its stem.

#include "mop/io/scene_input.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/core/error.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"
#include "test_support.hpp"

using namespace mop;

TEST(SceneInput, AKinectFrameReadsTheSameByEachOfItsNames) {
  MOP_REQUIRE_SHARED_DATA();
  const std::string stem = test::sharedData("kinect-frames/frame_20121214T142255.814212");
  const io::SceneInput ref = io::readSceneInput(stem + ".xml");
  EXPECT_TRUE(ref.kinect_frame);
  ASSERT_TRUE(ref.camera.has_value());
  EXPECT_EQ(ref.stem, "frame_20121214T142255.814212");
  EXPECT_EQ(ref.cloud.width, 640u);
  EXPECT_EQ(ref.cloud.height, 480u);
  // The same cloud as the frame read directly and turned into an organized cloud.
  const RgbdFrame f = io::readKinectFrame(stem + ".xml");
  const auto direct = toOrganizedCloud(f);
  ASSERT_EQ(direct->size(), ref.cloud.size());
  for (const std::string& name : {stem, stem + "_depth.tiff", stem + "_rgb.tiff"}) {
    EXPECT_TRUE(io::isKinectFrameInput(name)) << name;
    const io::SceneInput in = io::readSceneInput(name);
    EXPECT_EQ(in.stem, ref.stem) << name;
    ASSERT_EQ(in.cloud.size(), ref.cloud.size()) << name;
    std::size_t same = 0;
    for (std::size_t i = 0; i < in.cloud.size(); ++i) {
      const auto &a = in.cloud[i], &b = (*direct)[i];
      same += (std::isnan(a.z) && std::isnan(b.z)) || (a.z == b.z && a.rgba == b.rgba);
    }
    EXPECT_EQ(same, in.cloud.size()) << name;
    EXPECT_EQ(in.camera->intrinsics().fx, ref.camera->intrinsics().fx) << name;
  }
}

TEST(SceneInput, APcdCloudHasNoCameraAndBadPathsAreNamed) {
  MOP_REQUIRE_SHARED_DATA();
  const std::string pcd = test::sharedData("mosd/learn/learn0.pcd");
  EXPECT_FALSE(io::isKinectFrameInput(pcd));
  const io::SceneInput in = io::readSceneInput(pcd);
  EXPECT_FALSE(in.kinect_frame);
  EXPECT_FALSE(in.camera.has_value());
  EXPECT_EQ(in.stem, "learn0");
  EXPECT_EQ(in.cloud.size(), io::readPcdXYZRGBA(pcd)->size());
  EXPECT_FALSE(io::isKinectFrameInput("/nonexistent/cloud.pcd"));
  for (const std::string bad : {"/nonexistent/cloud.pcd", "/nonexistent/frame.xml"}) {
    try {
      io::readSceneInput(bad);
      ADD_FAILURE() << bad << " was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("/nonexistent/"), std::string::npos) << e.what();
    }
  }
}
