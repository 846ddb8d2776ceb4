#pragma once
//! \file turntable_set.hpp
//! What `mop synth turntable` renders and the contact sheet it draws: the object set of a preset
//! or a file, at most N instances per category and only the categories asked for.

#include <cstdint>
#include <string>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"
#include "mop/sim/turntable.hpp"

namespace mop::sim {

struct TurntableSetOptions {
  std::string preset;      //!< "mpi-ipa", "shapes" or "shapes-varied"; or
  std::string set_file;    //!< an object-set JSON file (docs/formats.md)
  int instances = 0;       //!< per category at most (0 = all; shapes: 0 = 20)
  std::string categories;  //!< comma-separated categories to keep (empty = all)

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.preset, field("--preset",
                      "built-in object library: mpi-ipa (the 18 classes of Table 1), "
                      "shapes (boxes and cylinders of random size and print, --instances of "
                      "each, default 20), or shapes-varied (the same classes, each taking turns "
                      "through closed, open and stacked kinds: lidded boxes, cups, bowls)"));
    v(o.set_file, field("--set", "object-set JSON file (docs/formats.md) instead of a preset"));
    v(o.instances,
      field("--instances", "at most N instances per class (0 = all, Table 1's counts)").atLeast(0));
    v(o.categories,
      field("--categories", "render only these categories of the set (comma-separated)"));
  }
};

//! An object-set document and the folder its relative mesh and texture paths start from.
struct TurntableSet {
  Json doc;
  std::string base_dir;
  //! {"categories": [in document order], "instances_per_category": {category: n}}.
  Json categoryCounts() const;
};

//! The set the options name, validated (sim::objectSetFromJson) before any output.
//! InvalidArgument for an unknown preset, neither or both of preset and file, and a category
//! that is not in the set; IoError naming a set file that is missing or malformed.
TurntableSet turntableSet(const TurntableSetOptions& options, std::uint64_t seed);

//! Keeps at most `cap` objects per category (cap <= 0: all), in document order; a malformed
//! document is returned as it is (objectSetFromJson names the problem).
Json capInstancesPerCategory(const Json& doc, int cap);

//! A PNG with one row per category of a turntable dataset: its name, then (colour, depth) of
//! view 0 for up to `instances` instances, cropped around the object's mask.
void writeTurntableContactSheet(const std::string& dataset_dir, const std::string& png,
                                int instances);

//! `mop synth turntable` as one call: the set (turntableSet), then the dump, the dataset and the
//! contact sheet asked for. Every option is checked before the first file is written.
struct TurntableRun {
  TurntableSetOptions set;
  TurntableRigOptions rig;  //!< its `randomize` comes from the `randomize` list below
  std::uint64_t seed = 1;
  std::string out;            //!< dataset folder (resumed when it holds this dataset)
  std::string dump_set;       //!< also write the object set as JSON
  std::string contact_sheet;  //!< also write view 0 of the first instances of every class
  std::string randomize;      //!< parseTurntableRandomization's list ("" = none)
  int sheet_instances = 3;

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.seed, field("--seed", "random seed (object draws and sensor noise)"));
    v(o.out,
      field("--out", "output dataset directory (resumes when it already holds this dataset)"));
    v(o.dump_set, field("--dump-set", "also write the object set as JSON to this file"));
    v(o.contact_sheet,
      field("--contact-sheet",
            "also write a PNG with view 0 (colour + ToF depth) of the first instances of every "
            "class"));
    v(o.sheet_instances,
      field("--sheet-instances", "instances per class on the contact sheet").range(1, 20));
    v(o.randomize, field("--randomize",
                         "vary per view (seeded): lighting, distance, elevation, background, "
                         "object-color, noise; comma-separated, or all / none"));
  }
};

//! The summary: {"objects"} for a dump alone; with `out` the dataset's TurntableRunSummary plus
//! "dataset", "views_per_s" and the views per category; "object_set" and "contact_sheet" when
//! written. InvalidArgument (the message starting "synth turntable: ") for neither out nor dump,
//! a contact sheet without out, a bad set or randomisation list.
Json runTurntable(const TurntableRun& run, const ProgressOptions& progress = {});

}  // namespace mop::sim
