#include "mop/scene/table_top_parameters.hpp"

#include <cmath>
#include <sstream>

#include "mop/core/error.hpp"

namespace mop::scene {
namespace {

using Type = TableTopParameter::Type;
using Setter = std::function<void(TableTopOptions&, const TableTopValue&)>;

struct Entry {
  TableTopParameter parameter;
  Setter set;  // empty for plain and cues (applied after the others)
};

std::string describe(const TableTopValue& v) {
  std::ostringstream s;
  std::visit([&s](const auto& x) { s << x; }, v);
  return s.str();
}

double asDouble(const std::string& name, const TableTopValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw InvalidArgument(name + ": expected a number, got " + describe(v));
}

std::int64_t asInt(const std::string& name, const TableTopValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) {
    if (std::isfinite(*d) && std::floor(*d) == *d) return static_cast<std::int64_t>(*d);
  }
  throw InvalidArgument(name + ": expected an integer, got " + describe(v));
}

bool asBool(const std::string& name, const TableTopValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  throw InvalidArgument(name + ": expected true or false, got " + describe(v));
}

std::int64_t asNonNegative(const std::string& name, const TableTopValue& v) {
  const std::int64_t i = asInt(name, v);
  if (i < 0) throw InvalidArgument(name + ": must be >= 0, got " + std::to_string(i));
  return i;
}

// A real-valued field, reached through `field`.
template <class F>
Entry real(const std::string& name, const std::string& help, F field) {
  return {
      {name, Type::kDouble, help,
       [field](const TableTopOptions& o) {
         return TableTopValue(static_cast<double>(field(const_cast<TableTopOptions&>(o))));
       }},
      [field, name](TableTopOptions& o, const TableTopValue& v) { field(o) = asDouble(name, v); }};
}

template <class F>
Entry flag(const std::string& name, const std::string& help, F field) {
  return {
      {name, Type::kBool, help,
       [field](const TableTopOptions& o) {
         return TableTopValue(static_cast<bool>(field(const_cast<TableTopOptions&>(o))));
       }},
      [field, name](TableTopOptions& o, const TableTopValue& v) { field(o) = asBool(name, v); }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    t.push_back(real("bandwidth", "mean-shift bandwidth [m]",
                     [](TableTopOptions& o) -> double& { return o.mean_shift.bandwidth; }));
    t.push_back(
        {{"kernel", Type::kString, "mean-shift kernel: flat or gaussian",
          [](const TableTopOptions& o) { return TableTopValue(toString(o.mean_shift.kernel)); }},
         [](TableTopOptions& o, const TableTopValue& v) {
           const auto* s = std::get_if<std::string>(&v);
           if (!s) throw InvalidArgument("kernel: expected flat or gaussian, got " + describe(v));
           o.mean_shift.kernel = meanShiftKernelFromString(*s);
         }});
    t.push_back(real("bin_size", "mean-shift voxel bin [m] (0 = none)",
                     [](TableTopOptions& o) -> double& { return o.mean_shift.bin_size; }));
    t.push_back(real("seed_spacing", "mean-shift seed grid [m] (0 = every bin)",
                     [](TableTopOptions& o) -> double& { return o.mean_shift.seed_spacing; }));
    t.push_back({{"min_points", Type::kInt, "drop clusters with fewer points",
                  [](const TableTopOptions& o) {
                    return TableTopValue(static_cast<std::int64_t>(o.min_cluster_points));
                  }},
                 [](TableTopOptions& o, const TableTopValue& v) {
                   o.min_cluster_points = static_cast<std::size_t>(asNonNegative("min_points", v));
                 }});
    t.push_back(real("plane_threshold", "RANSAC inlier distance [m]",
                     [](TableTopOptions& o) -> double& { return o.plane.distance_threshold; }));
    t.push_back(real("roi_x", "region of interest along the table x [m]",
                     [](TableTopOptions& o) -> double& { return o.roi.size_x; }));
    t.push_back(real("roi_y", "region of interest along the table y [m]",
                     [](TableTopOptions& o) -> double& { return o.roi.size_y; }));
    t.push_back(real("roi_min_height", "lowest point above the table [m]",
                     [](TableTopOptions& o) -> double& { return o.roi.min_height; }));
    t.push_back(real("roi_height", "region of interest height [m]",
                     [](TableTopOptions& o) -> double& { return o.roi.max_height; }));
    t.push_back({{"seed", Type::kInt, "RANSAC seed",
                  [](const TableTopOptions& o) {
                    return TableTopValue(static_cast<std::int64_t>(o.plane.seed));
                  }},
                 [](TableTopOptions& o, const TableTopValue& v) {
                   o.plane.seed = static_cast<std::uint64_t>(asNonNegative("seed", v));
                 }});
    t.push_back(flag("convex_merge", "re-merge connected fragments across convex boundaries",
                     [](TableTopOptions& o) -> bool& { return o.convex_merge.enabled; }));
    t.push_back(real("connect_radius", "convex merge: neighbour distance of voxel bins [m]",
                     [](TableTopOptions& o) -> double& { return o.convex_merge.connect_radius; }));
    t.push_back(real("normal_radius", "convex merge: PCA radius of the bin normals [m]",
                     [](TableTopOptions& o) -> double& { return o.convex_merge.normal_radius; }));
    t.push_back(
        real("flat_tolerance", "convex merge: normals closer than this are flat [deg]",
             [](TableTopOptions& o) -> double& { return o.convex_merge.flat_tolerance_deg; }));
    t.push_back(
        real("convex_fraction", "convex merge: share of convex or flat boundary to merge",
             [](TableTopOptions& o) -> double& { return o.convex_merge.min_convex_fraction; }));
    t.push_back({{"plain", Type::kBool, "the dissertation's pipeline alone (sec. 2.6.4)",
                  [](const TableTopOptions&) { return TableTopValue(false); }},
                 {}});
    t.push_back({{"cues", Type::kBool, "convex merge, support split and container merge",
                  [](const TableTopOptions& o) {
                    return TableTopValue(o.convex_merge.enabled && o.support_split.enabled &&
                                         o.container_merge.enabled);
                  }},
                 {}});
    t.push_back(flag("support_split", "split objects standing on others",
                     [](TableTopOptions& o) -> bool& { return o.support_split.enabled; }));
    t.push_back(flag("container_merge", "join a container's inside with its outside",
                     [](TableTopOptions& o) -> bool& { return o.container_merge.enabled; }));
    t.push_back(
        real("container_gap", "container merge: largest gap inside-outside [m]",
             [](TableTopOptions& o) -> double& { return o.container_merge.bridge_radius; }));
    t.push_back(
        real("container_concave", "container merge: concave share of an inside",
             [](TableTopOptions& o) -> double& { return o.container_merge.min_concave_fraction; }));
    t.push_back(
        real("support_min_height", "support split: lowest support face [m]",
             [](TableTopOptions& o) -> double& { return o.support_split.min_support_height; }));
    t.push_back(real("color_tolerance", "convex merge: colour cue distance (0 = off)",
                     [](TableTopOptions& o) -> double& { return o.convex_merge.color_tolerance; }));
    t.push_back(real("color_edge", "convex merge: chromaticity edge on flat boundaries (0 = off)",
                     [](TableTopOptions& o) -> double& { return o.convex_merge.color_edge; }));
    t.push_back(flag("footprint_split", "cut clusters whose top-view footprint has a neck",
                     [](TableTopOptions& o) -> bool& { return o.footprint_split.enabled; }));
    t.push_back(real("footprint_solidity", "footprint split: largest area / hull area",
                     [](TableTopOptions& o) -> double& { return o.footprint_split.max_solidity; }));
    t.push_back(real("footprint_neck", "footprint split: neck width share (0 = off)",
                     [](TableTopOptions& o) -> double& { return o.footprint_split.neck_ratio; }));
    t.push_back(
        real("footprint_neck_concave", "footprint neck cut: concave share across it (0 = none)",
             [](TableTopOptions& o) -> double& { return o.footprint_split.neck_min_concave; }));
    t.push_back(flag("color_edge_veto", "colour edge: convex boundaries across it do not merge",
                     [](TableTopOptions& o) -> bool& { return o.convex_merge.color_edge_veto; }));
    return t;
  }();
  return table;
}

}  // namespace

const std::vector<TableTopParameter>& tableTopParameters() {
  static const std::vector<TableTopParameter> list = [] {
    std::vector<TableTopParameter> l;
    for (const auto& e : entries()) l.push_back(e.parameter);
    return l;
  }();
  return list;
}

std::string toString(TableTopParameter::Type t) {
  switch (t) {
    case Type::kBool:
      return "bool";
    case Type::kInt:
      return "int";
    case Type::kDouble:
      return "double";
    case Type::kString:
      return "string";
  }
  return "?";
}

TableTopOptions tableTopOptionsFrom(const std::map<std::string, TableTopValue>& given) {
  TableTopOptions o;
  bool plain = false, cues = false;
  for (const auto& [name, value] : given) {
    const Entry* entry = nullptr;
    for (const auto& e : entries())
      if (e.parameter.name == name) entry = &e;
    if (!entry) {
      std::string known;
      for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + e.parameter.name;
      throw InvalidArgument("unknown scene option '" + name + "' (known: " + known + ")");
    }
    if (name == "plain") {
      plain = asBool(name, value);
    } else if (name == "cues") {
      cues = asBool(name, value);
    } else {
      entry->set(o, value);
    }
  }
  // As finalSceneOptions of `mop scene`: --plain, then --cues.
  if (plain) {
    const TableTopOptions d = TableTopOptions::dissertation();
    if (!given.count("bandwidth")) o.mean_shift.bandwidth = d.mean_shift.bandwidth;
    if (!given.count("color_edge")) o.convex_merge.color_edge = d.convex_merge.color_edge;
    if (!cues && !given.count("convex_merge")) o.convex_merge.enabled = false;
    if (!cues && !given.count("support_split")) o.support_split.enabled = false;
    if (!cues && !given.count("container_merge")) o.container_merge.enabled = false;
    if (!given.count("footprint_split")) o.footprint_split.enabled = false;
  }
  if (cues) {
    o.convex_merge.enabled = true;
    o.support_split.enabled = true;
    o.container_merge.enabled = true;
  }
  o.validate();
  return o;
}

}  // namespace mop::scene
