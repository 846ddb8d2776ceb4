#pragma once
//! \file descriptor.hpp
//! The descriptor interface of sec. 2.4. A descriptor turns the fused view of one segmented
//! object into a fixed-length vector. Local descriptors (SURF, self-similarity, SC3D) produce a
//! set of local vectors that a bag of words (bag_of_words.hpp) turns into a histogram.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/core/camera.hpp"

namespace mop::features {

enum class Modality { k2D, k3D };
inline const char* toString(Modality m) { return m == Modality::k2D ? "2d" : "3d"; }

//! What a descriptor sees: the fused colour + range view of one segmented object (sec. 2.3.1).
//! All images have the same size (612×612 for the dissertation's fused turntable views).
struct ObjectView {
  cv::Mat color;   //!< CV_8UC3, BGR
  cv::Mat mask;    //!< CV_8UC1, 255 = object; empty = the whole image is the object
  cv::Mat points;  //!< CV_32FC3, organized x y z [m] in the colour camera frame; NaN = missing
  PinholeCamera camera;    //!< the camera the view's pixel grid belongs to
  std::uint64_t seed = 0;  //!< seed for descriptors that sample at random (D2)
};

//! A global descriptor: one vector per view.
class Descriptor {
 public:
  virtual ~Descriptor() = default;
  virtual std::string name() const = 0;  //!< stable name: surf, phog, selfsim, color, d2, ...
  virtual Modality modality() const = 0;
  virtual int dim() const = 0;  //!< length of compute()'s result
  virtual bool isBagOfWords() const { return false; }
  //! The descriptor of the view; always dim() finite values (degenerate input gives a defined
  //! vector, e.g. all zeros, or throws DataError — never NaN).
  virtual std::vector<float> compute(const ObjectView& view) const = 0;
};

//! A local descriptor: a set of vectors per view (rows of a CV_32F matrix, n × localDim()).
class LocalDescriptor {
 public:
  virtual ~LocalDescriptor() = default;
  virtual std::string name() const = 0;
  virtual Modality modality() const = 0;
  virtual int localDim() const = 0;
  //! n × localDim() CV_32F matrix; n may be 0 (no keypoints).
  virtual cv::Mat computeLocal(const ObjectView& view) const = 0;
};

}  // namespace mop::features
