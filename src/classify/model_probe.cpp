// looksLikeModel (model_file.hpp), apart from the model reader: `mop info` sniffs a file
// without linking the classifier.
#include <cstdint>
#include <fstream>

#include "mop/classify/model_file.hpp"

namespace mop::classify {

bool looksLikeModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || n != std::string(kModelMagic).size()) return false;
  std::string magic(n, '\0');
  in.read(magic.data(), static_cast<std::streamsize>(n));
  return in && magic == kModelMagic;
}

}  // namespace mop::classify
