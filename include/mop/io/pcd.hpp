#pragma once
//! \file pcd.hpp
//! PCD point clouds (PCL's format, v0.5–0.7, ascii / binary / binary_compressed), including the
//! labelled mOSD clouds (`label x y z rgba`). mop validates the header, checks that the file
//! holds all the data the header announces and decodes the body itself (PCL's PCDReader is
//! the peer its tests compare with): a truncated or corrupt file is an IoError naming the
//! file, never a crash or a silently short cloud.

#include <pcl/PCLPointCloud2.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mop/io/point_cloud.hpp"

namespace mop::io {

//! One field of a PCD file (FIELDS/SIZE/TYPE/COUNT).
struct PcdField {
  std::string name;
  int size = 4;     //!< bytes per element (1, 2, 4 or 8)
  char type = 'F';  //!< 'I' signed, 'U' unsigned, 'F' float
  int count = 1;    //!< elements
};

//! The parsed and validated header of a PCD file.
struct PcdHeader {
  std::string version;  //!< e.g. "0.7"
  std::vector<PcdField> fields;
  std::uint32_t width = 0, height = 0;
  std::size_t points = 0;
  std::string data;                    //!< "ascii", "binary" or "binary_compressed"
  std::size_t data_offset = 0;         //!< byte offset of the body
  std::size_t pointStep() const;       //!< bytes per point
  std::size_t valuesPerPoint() const;  //!< elements per point (the sum of the fields' COUNTs)
  bool hasField(const std::string& name) const;
  bool organized() const { return height > 1; }
};

//! Reads and validates the header, and checks the body's size against it (binary: the full
//! point data present; binary_compressed: the compressed block complete and its announced
//! uncompressed size matching POINTS × point step). IoError names the file and the problem.
PcdHeader readPcdHeader(const std::string& path);

//! A cloud with per-point labels (empty when the file has no `label` field).
//! The whole file decoded by mop (ascii, binary, binary_compressed) into PCL's generic cloud:
//! one field per header field at consecutive offsets, as PCL's PCDReader gives it. Throws
//! IoError naming the file on anything the header does not announce exactly. The second form
//! also returns the validated header.
pcl::PCLPointCloud2 readPcdBlob(const std::string& path);
pcl::PCLPointCloud2 readPcdBlob(const std::string& path, PcdHeader& header);

struct LabelledCloud {
  CloudXYZRGBA::Ptr cloud;  //!< organized when the file is (NaN = invalid point)
  std::vector<std::uint32_t>
      labels;  //!< one per point, row-major; mOSD: 0 invalid, 1-9 table, ≥ 20 objects
  bool hasLabels() const { return !labels.empty(); }
};

//! Reads x y z (required) and rgb/rgba (optional: white when absent) and label (optional).
//! A cloud with 0 points is an IoError ("empty cloud").
LabelledCloud readPcd(const std::string& path);
//! Same as readPcd(path).cloud.
CloudXYZRGBA::Ptr readPcdXYZRGBA(const std::string& path);

//! What `mop info` reports for a cloud file.
struct CloudSummary {
  std::size_t points = 0;
  std::size_t valid_points = 0;  //!< points with finite x, y, z
  std::uint32_t width = 0, height = 0;
  std::vector<std::string> fields;
  std::map<std::uint32_t, std::size_t> labels;  //!< label → count; empty when unlabelled
  bool labelled = false;
};
CloudSummary summarizePcd(const std::string& path);

//! Writes a binary_compressed PCD (with a label field when `labels` is non-empty) atomically.
void writePcd(const std::string& path, const CloudXYZRGBA& cloud,
              const std::vector<std::uint32_t>& labels = {});

}  // namespace mop::io
