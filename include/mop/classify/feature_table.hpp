#pragma once
//! \file feature_table.hpp
//! The descriptors of every view of a dataset, as the evaluation protocol consumes them:
//! global descriptors as vectors, bag-of-words descriptors (surf, selfsim, sc3d) as their local
//! descriptor sets, so that vocabularies can be built from the training objects of each split.

#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/core/json.hpp"

namespace mop::classify {

struct DescriptorColumn {
  std::string name;  //!< surf, phog, selfsim, color, d2, shape_index, sc3d, depth_buffer, ...
  std::string modality = "2d";    //!< "2d" or "3d"
  bool bow = false;               //!< local descriptor quantised by a bag of words
  int dim = 0;                    //!< global dimension, or local dimension for bow
  Json options = Json::object();  //!< the descriptor's options (recorded in models)
};

struct ViewFeatures {
  std::string category;
  std::string instance;                    //!< object name, unique within its category
  int view = 0;                            //!< view index within the object (turntable step)
  double angle_deg = std::nan("");         //!< turntable angle when known
  std::vector<std::vector<float>> global;  //!< per column; empty for bow columns
  std::vector<cv::Mat> local;              //!< per column; n × dim CV_32F for bow columns
  //! Per column: extraction failed for this view (the view is then excluded, and reported).
  std::vector<bool> failed;
};

struct FeatureTable {
  std::vector<DescriptorColumn> columns;
  std::vector<ViewFeatures> views;
  std::string source;  //!< where it came from (file or dataset), for messages
  //! DataError naming the view and column on inconsistent sizes or non-finite values.
  void validate() const;
  int columnIndex(const std::string& name) const;  //!< −1 when absent
};

}  // namespace mop::classify

namespace mop::features {
class FeatureFile;
}

namespace mop::classify {
//! The table of a feature file written by `mop features` (global rows as vectors, local
//! descriptor matrices for bag-of-words columns).
FeatureTable featureTableFromFile(const features::FeatureFile& file, const std::string& where);
//! Loads and converts a feature file; IoError names the file.
FeatureTable loadFeatureTable(const std::string& path);
}  // namespace mop::classify
