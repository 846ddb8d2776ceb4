#pragma once
//! \file synthetic_scene.hpp
//! Procedural in-hand test scenes, ray-cast by code (no renderer): a textured box (the held
//! object) with an optional grey "hand" slab below it, in front of a textured background plane
//! (tiles of muted colours with value-noise texture), seen by a rectified stereo pair, with the
//! exact object mask. For tests, benchmarks and for evaluating the segmenter when the simulator
//! (mop::sim, which renders the real in-hand rig) is not at hand.

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>

#include "mop/core/camera.hpp"

namespace mop::segment {

struct SyntheticInHandScene {
  PinholeCamera camera;     //!< left eye (320×240 by default)
  double baseline = 0.068;  //!< [m], the right eye sits at +x, rectified
  cv::Mat left, right;      //!< CV_8UC3 BGR
  cv::Mat mask;             //!< CV_8UC1 ground truth of the object (255)
  Eigen::Isometry3d T_object_in_camera = Eigen::Isometry3d::Identity();  //!< true box pose
  Eigen::Vector3d object_size = Eigen::Vector3d::Zero();                 //!< true edges [m]
  //! The expected object centre as forward kinematics would give it (true centre + error).
  Eigen::Isometry3d T_expected_in_camera = Eigen::Isometry3d::Identity();
};

struct SyntheticInHandOptions {
  int width = 320, height = 240;        //!< [px]
  double fx = 257.0;                    //!< focal length [px] (about the iCub eyes at 320×240)
  bool hand = true;                     //!< a grey slab touching the object from below
  double noise_sigma = 3.0;             //!< pixel noise [8-bit levels]
  double expected_offset_error = 0.01;  //!< σ of the expected-centre error per axis [m]
};

//! Scene number `seed`: object size 5–10 cm per edge at 30–40 cm, random attitude, background
//! plane at 0.8–1.5 m. Same seed and options → identical images.
SyntheticInHandScene makeSyntheticInHandScene(std::uint64_t seed,
                                              const SyntheticInHandOptions& options = {});

}  // namespace mop::segment
