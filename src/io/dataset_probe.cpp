// DatasetReader::looksLikeDataset and the index path, apart from the view reader and writer of
// dataset.cpp: `mop info` recognises a dataset without linking the image codecs.
#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"

namespace fs = std::filesystem;

namespace mop::io {

std::string datasetIndexPath(const std::string& dir) {
  return (fs::path(dir) / kDatasetIndexName).string();
}

bool DatasetReader::looksLikeDataset(const std::string& dir) {
  std::error_code ec;
  const std::string index = datasetIndexPath(dir);
  if (!fs::is_regular_file(index, ec)) return false;
  try {
    const Json j = readJsonFile(index);
    return j.is_object() && j.value("format", std::string()) == kDatasetFormat;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace mop::io
