#include "mop/features/registry.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/features/options_json.hpp"

namespace mop::features {

void rejectUnknownOptions(const Json& obj, std::initializer_list<const char*> allowed,
                          const std::string& where) {
  if (!obj.is_object()) throw InvalidArgument(where + " = " + obj.dump() + ": expected an object");
  const std::set<std::string> ok(allowed.begin(), allowed.end());
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (ok.count(it.key())) continue;
    std::string known;
    for (const char* a : allowed) known += std::string(known.empty() ? "" : ", ") + a;
    throw InvalidArgument(where + "." + it.key() + " = " + it.value().dump() +
                          ": unknown option (known: " + known + ")");
  }
}

int DescriptorInstance::dim() const {
  if (local) return local->localDim();
  if (global) return global->dim();
  throw InvalidArgument("descriptor '" + name + "' has neither a global nor a local part");
}

void DescriptorRegistry::add(const std::string& name, DescriptorFactory factory) {
  if (contains(name)) throw InvalidArgument("descriptor name '" + name + "': already registered");
  if (!factory) throw InvalidArgument("descriptor '" + name + "': empty factory");
  entries_.emplace_back(name, std::move(factory));
}

bool DescriptorRegistry::contains(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.first == name) return true;
  return false;
}

DescriptorInstance DescriptorRegistry::create(const std::string& name, const Json& options) const {
  for (const auto& e : entries_) {
    if (e.first != name) continue;
    DescriptorInstance d = e.second(options.is_null() ? Json::object() : options);
    if (d.name != name || (!d.global == !d.local))
      throw InvalidArgument("descriptor '" + name + "': factory returned an inconsistent instance");
    return d;
  }
  std::string known;
  for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.first;
  throw InvalidArgument("descriptor = '" + name + "': unknown descriptor (known: " + known + ")");
}

std::vector<std::string> DescriptorRegistry::names() const {
  std::vector<std::string> n;
  for (const auto& e : entries_) n.push_back(e.first);
  return n;
}

DescriptorRegistry builtinRegistry() {
  DescriptorRegistry r;
  register2dDescriptors(r);
  register3dDescriptors(r);
  return r;
}

Json describeDescriptors(const DescriptorRegistry& registry) {
  Json list = Json::array();
  for (const auto& name : registry.names()) {
    const DescriptorInstance d = registry.create(name);
    list.push_back({{"name", name},
                    {"modality", toString(d.modality)},
                    {"dim", d.dim()},
                    {"bow", d.isBagOfWords()},
                    {"options", d.options}});
  }
  return list;
}

std::string describeDescriptorsText(const DescriptorRegistry& registry) {
  std::ostringstream s;
  for (const auto& d : describeDescriptors(registry))
    s << d["name"].get<std::string>() << "  " << d["modality"].get<std::string>() << "  dim "
      << d["dim"] << (d["bow"].get<bool>() ? "  (local, bag of words)" : "") << "\n";
  return s.str();
}

std::vector<DescriptorInstance> createDescriptors(const DescriptorRegistry& registry,
                                                  const std::vector<std::string>& names,
                                                  const std::string& options_path) {
  Json options = Json::object();
  if (!options_path.empty()) {
    options = readJsonFile(options_path);
    if (!options.is_object())
      throw IoError(options_path, "expected a JSON object {\"<descriptor>\": {options}, ...}");
    for (const auto& [name, o] : options.items()) {
      if (!registry.contains(name))
        throw IoError(options_path, "unknown descriptor '" + name + "'");
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw IoError(options_path,
                      "options for '" + name + "', which is not among the selected descriptors");
      if (!o.is_object())
        throw IoError(options_path, "'" + name + "': expected an object of option fields");
    }
  }
  std::vector<DescriptorInstance> selected;
  for (const auto& n : names) {
    if (!options.contains(n)) {
      selected.push_back(registry.create(n));
      continue;
    }
    try {
      selected.push_back(registry.create(n, options.at(n)));
    } catch (const InvalidArgument& e) {
      throw IoError(options_path, "'" + n + "': " + e.what());
    }
  }
  return selected;
}

}  // namespace mop::features
