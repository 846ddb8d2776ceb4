#pragma once
//! \file feature_file.hpp
//! The feature file written by `mop features DATASET --out FILE` (docs/formats.md, "mop feature
//! file"): for every view of a dataset, the value of every descriptor — a 1 × dim vector for
//! the global descriptors and the n × localDim matrix of local descriptors for the bag-of-words
//! ones (surf, selfsim, sc3d), so a classifier builds its vocabularies from training objects
//! only. The header records each descriptor's complete options; loaders compare them with the
//! options they expect (FeatureFile::requireOptions) and refuse a mismatch.
//!
//! Writing is resumable: records are appended to FILE.partial, each with a checksum; a rerun
//! with the same header keeps the complete records and continues; finish() appends the end
//! marker and renames FILE.partial to FILE, so FILE is only ever complete.

#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

inline constexpr int kFeatureFileVersion = 1;

//! One descriptor column of a feature file.
struct FeatureColumn {
  std::string name;
  Modality modality = Modality::k2D;
  bool bow = false;  //!< true: per view an n × dim matrix of local descriptors
  int dim = 0;       //!< global dimension, or local dimension when bow
  Json options = Json::object();
  bool operator==(const FeatureColumn& o) const;
};

struct FeatureFileHeader {
  std::string dataset;  //!< what the features were computed from (e.g. the dataset directory)
  std::vector<FeatureColumn> columns;
  Json extra = Json::object();
  Json toJson() const;
  static FeatureFileHeader fromJson(const Json& j, const std::string& where);
  //! Index of the column named `name`, or -1.
  int column(const std::string& name) const;
};

//! The descriptors of one view.
struct ViewFeatures {
  std::string category, instance;
  int index = 0;
  std::vector<cv::Mat> values;  //!< one CV_32F matrix per column (1 × dim, or n × dim for bow)
  std::string key() const;      //!< "category/instance/view_NNNN"
};

//! A complete feature file in memory.
class FeatureFile {
 public:
  //! Reads and validates FILE (magic, version, header, every record's checksum and shape, the
  //! end marker); IoError names the file and the problem.
  static FeatureFile load(const std::string& path);
  //! Only the header of FILE (magic, version, header JSON and its checksum; the records are not
  //! read): what a file was computed from, cheaply. IoError names the file and the problem.
  static FeatureFileHeader readHeader(const std::string& path);
  const FeatureFileHeader& header() const { return header_; }
  //! Views sorted by key.
  const std::vector<ViewFeatures>& views() const { return views_; }
  //! Column index of `name`; IoError when the file has no such descriptor or its options
  //! differ from `options` (the mismatch is named).
  int requireOptions(const std::string& name, const Json& options) const;

 private:
  std::string path_;
  FeatureFileHeader header_;
  std::vector<ViewFeatures> views_;
};

//! Appends views to FILE.partial; finish() makes FILE. Not thread-safe: one writer thread.
class FeatureFileWriter {
 public:
  //! Starts FILE.partial, or, when it exists with the same header and `resume`, keeps its
  //! complete records (a torn last record is cut off). IoError when FILE.partial exists with a
  //! different header (the difference is named) or cannot be written.
  FeatureFileWriter(const std::string& path, const FeatureFileHeader& header, bool resume = true);
  ~FeatureFileWriter();  //!< leaves FILE.partial for a later resume unless finished
  FeatureFileWriter(const FeatureFileWriter&) = delete;
  FeatureFileWriter& operator=(const FeatureFileWriter&) = delete;

  bool has(const std::string& key) const { return done_.count(key) > 0; }
  std::size_t size() const { return done_.size(); }
  std::size_t resumed() const { return resumed_; }
  //! DataError when the values do not match the header's columns (count, type, dims, finite).
  void append(const ViewFeatures& view);
  //! Writes the end marker, closes and renames FILE.partial to FILE.
  void finish();

 private:
  std::string path_, partial_;
  FeatureFileHeader header_;
  std::FILE* file_ = nullptr;
  std::set<std::string> done_;
  std::size_t resumed_ = 0;
  bool finished_ = false;
};

//! A feature file kept from an earlier run is reused only for the same input: IoError naming
//! `file` when its dataset field is not `dataset_id`, or when `options_path` (a descriptor
//! options file as createDescriptors reads; empty = none) sets an option the file's columns do
//! not have or have with another value (`hint` says what to do instead).
void requireFeaturesOf(const std::string& file, const std::string& dataset_id,
                       const std::string& hint, const std::string& options_path = "");

}  // namespace mop::features
