#include "mop/active/object_memory.hpp"

#include <set>

#include "mop/active/memory_database.hpp"
#include "mop/core/error.hpp"
#include "mop/core/json.hpp"

namespace mop::active {

void ObjectMemory::add(ObjectModel model) {
  if (model.name.empty()) throw InvalidArgument("ObjectModel.name: must not be empty");
  for (const auto& o : objects_)
    if (o.name == model.name)
      throw InvalidArgument("ObjectModel.name = " + model.name + ": duplicate");
  if (model.keyframes.empty())
    throw InvalidArgument("ObjectModel " + model.name + ": has no keyframes");
  for (const auto& k : model.keyframes) {
    if (dim_ < 0) dim_ = static_cast<int>(k.feature.size());
    if (k.feature.size() != dim_ || dim_ == 0)
      throw InvalidArgument("ObjectModel " + model.name + ": keyframe feature dimension " +
                            std::to_string(k.feature.size()) + " differs from " +
                            std::to_string(dim_));
    if (!k.feature.allFinite())
      throw InvalidArgument("ObjectModel " + model.name + ": keyframe feature is not finite");
  }
  objects_.push_back(std::move(model));
}

std::size_t ObjectMemory::keyframeCount() const {
  std::size_t n = 0;
  for (const auto& o : objects_) n += o.keyframes.size();
  return n;
}

void ObjectMemory::save(const std::string& path) const {
  Json objs = Json::array();
  for (const auto& o : objects_) {
    Json kfs = Json::array();
    for (const auto& k : o.keyframes) {
      kfs.push_back(
          {{"feature", std::vector<float>(k.feature.data(), k.feature.data() + k.feature.size())},
           {"theta", k.viewpoint.theta},
           {"phi", k.viewpoint.phi},
           {"joints", std::vector<double>(k.joints.data(), k.joints.data() + k.joints.size())}});
    }
    objs.push_back({{"name", o.name}, {"keyframes", kfs}});
  }
  writeJsonFile(path,
                {{"format", "mop-object-memory"}, {"version", kFormatVersion}, {"objects", objs}});
}

ObjectMemory ObjectMemory::load(const std::string& path) {
  if (isSqliteFile(path)) return MemoryDatabase::openForReading(path).load();
  const Json j = readJsonFile(path);
  if (requireJson<std::string>(j, "format", path) != "mop-object-memory")
    throw IoError(path, "not a mop object memory (field 'format')");
  const int version = requireJson<int>(j, "version", path);
  if (version != kFormatVersion)
    throw IoError(path, "object memory format version " + std::to_string(version) +
                            " is not supported (expected " + std::to_string(kFormatVersion) + ")");
  ObjectMemory m;
  for (const auto& o : requireJson<Json>(j, "objects", path)) {
    ObjectModel model;
    model.name = requireJson<std::string>(o, "name", path);
    for (const auto& k : requireJson<Json>(o, "keyframes", path)) {
      Keyframe kf;
      const auto f = requireJson<std::vector<float>>(k, "feature", path);
      kf.feature = Eigen::Map<const Eigen::VectorXf>(f.data(), f.size());
      kf.viewpoint = {requireJson<double>(k, "theta", path), requireJson<double>(k, "phi", path)};
      const auto q = requireJson<std::vector<double>>(k, "joints", path);
      kf.joints = Eigen::Map<const Eigen::VectorXd>(q.data(), q.size());
      model.keyframes.push_back(std::move(kf));
    }
    try {
      m.add(std::move(model));
    } catch (const InvalidArgument& e) {
      throw IoError(path, e.what());
    }
  }
  return m;
}

bool KeyframeSelector::offer(const Eigen::VectorXf& feature) {
  if (!has_last_ || (feature - last_).norm() > threshold_) {
    last_ = feature;
    has_last_ = true;
    return true;
  }
  return false;
}

}  // namespace mop::active
