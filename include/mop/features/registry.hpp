#pragma once
//! \file registry.hpp
//! Descriptors by name. Every descriptor of sec. 2.4 is registered under its stable name
//! (surf, phog, selfsim, color, d2, shape_index, sc3d, depth_buffer) with a factory that takes
//! its options as JSON (missing fields = the dissertation's defaults, unknown fields rejected)
//! and returns either a global Descriptor or a LocalDescriptor (bag of words, Table 2).
//!
//! Usage:
//! \code
//!   const auto registry = mop::features::builtinRegistry();
//!   auto surf = registry.create("surf");                      // defaults
//!   auto phog = registry.create("phog", {{"bins", 20}});      // one field changed
//!   cv::Mat locals = surf.local->computeLocal(view);
//! \endcode

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

//! One descriptor made by the registry: exactly one of `global` and `local` is set.
struct DescriptorInstance {
  std::string name;
  Modality modality = Modality::k2D;
  //! The complete options (every field, defaults filled in), as the descriptor's toJson()
  //! writes them; the feature file records this to detect mismatches on load.
  Json options = Json::object();
  std::shared_ptr<const Descriptor> global;      //!< set for global descriptors
  std::shared_ptr<const LocalDescriptor> local;  //!< set for bag-of-words descriptors

  bool isBagOfWords() const { return local != nullptr; }
  //! Length of one vector: the global dimension, or the local dimension for bag of words
  //! (the view-level histogram then has the vocabulary's size, 50 by default).
  int dim() const;
};

//! Makes a descriptor from (possibly partial) JSON options; throws InvalidArgument naming the
//! field on unknown fields, wrong types or values that fail the options' validate().
using DescriptorFactory = std::function<DescriptorInstance(const Json& options)>;

class DescriptorRegistry {
 public:
  //! Registers `name`; throws InvalidArgument if the name is already taken.
  void add(const std::string& name, DescriptorFactory factory);
  bool contains(const std::string& name) const;
  //! InvalidArgument "unknown descriptor 'x' (known: ...)" for a name not registered.
  DescriptorInstance create(const std::string& name, const Json& options = Json::object()) const;
  //! Names in registration order.
  std::vector<std::string> names() const;

 private:
  std::vector<std::pair<std::string, DescriptorFactory>> entries_;
};

//! The descriptors `names` made by `registry` with the options of the JSON file `options_path`
//! ({"<descriptor>": {options}, ...}; empty path = defaults). Every problem is an IoError naming
//! the file: unknown or unselected descriptor, not an object, invalid fields.
std::vector<DescriptorInstance> createDescriptors(const DescriptorRegistry& registry,
                                                  const std::vector<std::string>& names,
                                                  const std::string& options_path);

//! `mop features --list --json`: [{"name", "modality", "dim", "bow", "options"}, ...] in the
//! registry's order, the options complete (every field with its default).
Json describeDescriptors(const DescriptorRegistry& registry);
//! `mop features --list`: one line per descriptor (name, modality, dimension, bag of words).
std::string describeDescriptorsText(const DescriptorRegistry& registry);

//! Registers surf, phog, selfsim, color (src/features/registry_2d.cpp).
void register2dDescriptors(DescriptorRegistry& registry);
//! Registers d2, shape_index, sc3d, depth_buffer (src/features/registry_3d.cpp).
void register3dDescriptors(DescriptorRegistry& registry);

//! Every built-in descriptor, 2D first, in the order of Table 2.
DescriptorRegistry builtinRegistry();

}  // namespace mop::features
