#pragma once
//! \file object_memory.hpp
//! What the robot remembers of the objects it explored (sec. 3.4): per object, keyframes with
//! their appearance feature, the viewpoint on the view sphere and the joint configuration they
//! were seen at. Kept in an SQLite database (memory_database.hpp); the versioned JSON file of
//! save()/load() is the export format (without thumbnails). load() reads either.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mop/active/view_sphere.hpp"

namespace mop::active {

struct Keyframe {
  Keyframe() = default;
  Keyframe(Eigen::VectorXf feature_, Viewpoint viewpoint_, Eigen::VectorXd joints_ = {},
           cv::Mat thumbnail_ = {})
      : feature(std::move(feature_)),
        viewpoint(viewpoint_),
        joints(std::move(joints_)),
        thumbnail(std::move(thumbnail_)) {}
  Eigen::VectorXf feature;  //!< appearance descriptor (colour histogram in the dissertation)
  Viewpoint viewpoint;      //!< where on the object's view sphere it was seen
  Eigen::VectorXd joints;   //!< joint configuration s_i [rad] (Eq. 5); may be empty
  cv::Mat thumbnail;        //!< small BGR image of the view (CV_8UC3); may be empty
};

struct ObjectModel {
  std::string name;
  std::vector<Keyframe> keyframes;
};

class ObjectMemory {
 public:
  static constexpr int kFormatVersion = 1;

  //! Adds an object; throws InvalidArgument on a duplicate name, no keyframes, or a feature
  //! dimension that differs from the objects already stored.
  void add(ObjectModel model);
  const std::vector<ObjectModel>& objects() const { return objects_; }
  std::size_t size() const { return objects_.size(); }
  int featureDim() const { return dim_; }
  std::size_t keyframeCount() const;

  void save(const std::string& path) const;
  //! Reads a JSON memory or an SQLite memory database (told apart by the file's header).
  //! Throws IoError naming the file and the problem for a wrong version or malformed content.
  static ObjectMemory load(const std::string& path);

 private:
  std::vector<ObjectModel> objects_;
  int dim_ = -1;
};

//! Keyframe selection (sec. 3.2.1): a frame becomes a keyframe when its feature distance to the
//! last keyframe exceeds a threshold (the dissertation's text says "drops below"; a new keyframe
//! is meant to mark visual change, so we keep views that differ enough).
class KeyframeSelector {
 public:
  explicit KeyframeSelector(double threshold) : threshold_(threshold) {}
  //! True when `feature` should become a keyframe (the first frame always does).
  bool offer(const Eigen::VectorXf& feature);
  void reset() { has_last_ = false; }

 private:
  double threshold_;
  bool has_last_ = false;
  Eigen::VectorXf last_;
};

}  // namespace mop::active
