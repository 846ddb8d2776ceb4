#pragma once
//! \file household.hpp
//! The procedural household object library of the turntable dataset (sec. 2.3, Table 1): 18
//! categories, each instance a seeded random draw of shape parameters, proportions, colours and
//! printed textures. Instances of a class differ the way real ones do (no class has one fixed
//! colour), and some classes overlap in the ways the dissertation reports: cans vs drink
//! cartons (similar size and printed labels), dish liquids vs bottles (both tall bottles with a
//! cap), cartons vs books (upright boxes from some views). Every object is emitted as an element
//! of the object-set JSON format, so a generated library can be dumped, edited and reloaded.

#include <cstdint>
#include <string>
#include <vector>

#include "mop/core/json.hpp"

namespace mop::sim {

struct HouseholdCategory {
  std::string name;   //!< e.g. "drink_cartons"
  std::string label;  //!< as in Table 1, e.g. "Drink cartons"
  int count = 0;      //!< instances in the MPI-IPA dataset (Table 1)
  //! Propped up on a stand on the turntable instead of resting on it (sec. 2.3: silverware and
  //! scissors).
  bool on_stand = false;
};

//! The 18 classes of Table 1 with their instance counts (163 objects in total).
std::vector<HouseholdCategory> mpiIpaCategories();

//! One instance (0-based) of a category as an object-set "objects" element, named
//! "<category>_<NN>" (NN = instance + 1). The draw depends only on (category, instance, seed),
//! so capping the number of instances does not change the others. Throws InvalidArgument for an
//! unknown category.
Json householdObject(const std::string& category, int instance, std::uint64_t seed);

//! The whole MPI-IPA library as an object-set document: every category of Table 1 with
//! min(count, max_instances) instances (max_instances <= 0: all).
Json mpiIpaObjectSet(int max_instances, std::uint64_t seed);

}  // namespace mop::sim
