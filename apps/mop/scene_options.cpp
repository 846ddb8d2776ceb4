// The segmentation flags of `mop scene` and `mop eval-seg` (scene_options.hpp).

#include "scene_options.hpp"

namespace mop::cli {

using scene::TableTopOptions;

void addSceneOptions(CLI::App* cmd, TableTopOptions& o, std::string& kernel, bool& plain) {
  cmd->add_option("--bandwidth", o.mean_shift.bandwidth, "mean-shift bandwidth [m]")
      ->capture_default_str();
  cmd->add_option("--kernel", kernel, "mean-shift kernel: flat or gaussian")->capture_default_str();
  cmd->add_option("--bin-size", o.mean_shift.bin_size, "mean-shift voxel bin [m] (0 = none)")
      ->capture_default_str();
  cmd->add_option("--seed-spacing", o.mean_shift.seed_spacing,
                  "mean-shift seed grid [m] (0 = every bin)")
      ->capture_default_str();
  cmd->add_option("--min-points", o.min_cluster_points, "drop clusters with fewer points")
      ->capture_default_str();
  cmd->add_option("--plane-threshold", o.plane.distance_threshold, "RANSAC inlier distance [m]")
      ->capture_default_str();
  cmd->add_option("--roi-x", o.roi.size_x, "region of interest along the table x [m]")
      ->capture_default_str();
  cmd->add_option("--roi-y", o.roi.size_y, "region of interest along the table y [m]")
      ->capture_default_str();
  cmd->add_option("--roi-min-height", o.roi.min_height,
                  "lowest point above the table [m] (default changed from 1 cm to 5 mm: higher "
                  "recall on mOSD, docs/scene.md)")
      ->capture_default_str();
  cmd->add_option("--roi-height", o.roi.max_height, "region of interest height [m]")
      ->capture_default_str();
  cmd->add_option("--seed", o.plane.seed, "RANSAC seed")->capture_default_str();
  cmd->add_flag("--convex-merge", o.convex_merge.enabled,
                "beyond the dissertation (on by default; with --plain: only this cue): split "
                "clusters into connected fragments and re-merge "
                "them across convex boundaries (normal cue)");
  cmd->add_option("--connect-radius", o.convex_merge.connect_radius,
                  "--convex-merge: neighbour distance of voxel bins [m]")
      ->capture_default_str();
  cmd->add_option("--normal-radius", o.convex_merge.normal_radius,
                  "--convex-merge: PCA radius of the bin normals [m]")
      ->capture_default_str();
  cmd->add_option("--flat-tolerance", o.convex_merge.flat_tolerance_deg,
                  "--convex-merge: normals closer than this count as flat [deg]")
      ->capture_default_str();
  cmd->add_option("--convex-fraction", o.convex_merge.min_convex_fraction,
                  "--convex-merge: merge when this share of the boundary is convex or flat")
      ->capture_default_str();
  cmd->add_flag("--plain", plain,
                "the dissertation's pipeline alone (sec. 2.6.4): mean shift at 8 cm, no cues, no "
                "colour edge, no "
                "footprint split; --bandwidth and the cue flags given with it still apply");
  cmd->add_flag_callback(
      "--cues",
      [&o] {
        o.convex_merge.enabled = true;
        o.support_split.enabled = true;
        o.container_merge.enabled = true;
      },
      "beyond the dissertation, on by default: --convex-merge --support-split --container-merge "
      "(normal cues; bandwidth unchanged; after --plain: the plain bandwidth with the cues)");
  cmd->add_flag("--support-split", o.support_split.enabled,
                "beyond the dissertation (on by default): split objects standing on others at the "
                "visible top "
                "face below them");
  cmd->add_flag(
      "--container-merge", o.container_merge.enabled,
      "beyond the dissertation (on by default): join a concave cluster (a bowl's inside) with the "
      "cluster of the same height next to it (its outside)");
  cmd->add_option("--container-gap", o.container_merge.bridge_radius,
                  "--container-merge: largest gap between inside and outside [m]")
      ->capture_default_str();
  cmd->add_option("--container-concave", o.container_merge.min_concave_fraction,
                  "--container-merge: concave share of the curved surface of an inside")
      ->capture_default_str();
  cmd->add_option("--support-min-height", o.support_split.min_support_height,
                  "--support-split: lowest support face above the table [m]")
      ->capture_default_str();
  cmd->add_option("--color-tolerance", o.convex_merge.color_tolerance,
                  "--convex-merge: colour cue, concave boundaries of similar RGB (distance below "
                  "this, 0 = off) merge too")
      ->capture_default_str();
  cmd->add_option("--color-edge", o.convex_merge.color_edge,
                  "--convex-merge: colour edge, flat boundaries whose chromaticity differs by more "
                  "than this "
                  "(0-1.4, 0 = off) do not merge")
      ->capture_default_str();
  cmd->add_flag(
      "--footprint-split", o.footprint_split.enabled,
      "beyond the dissertation (on by default): cut clusters whose top-view footprint has a neck "
      "(objects side by side in contact)");
  cmd->add_option("--footprint-solidity", o.footprint_split.max_solidity,
                  "--footprint-split: only footprints whose area / convex hull area is below this")
      ->capture_default_str();
  cmd->add_option("--footprint-neck", o.footprint_split.neck_ratio,
                  "--footprint-split: also cut where the footprint's width along its major axis "
                  "falls below this "
                  "share of its widest parts (0 = off)")
      ->capture_default_str();
  cmd->add_option("--footprint-neck-concave", o.footprint_split.neck_min_concave,
                  "--footprint-neck: cut only where at least this share of the bin pairs across "
                  "the cut is concave (0 = no check)")
      ->capture_default_str();
  cmd->add_flag("--color-edge-veto", o.convex_merge.color_edge_veto,
                "--color-edge: convex boundaries across the colour edge do not merge either");
}

TableTopOptions finalSceneOptions(const CLI::App* cmd, TableTopOptions o, const std::string& kernel,
                                  bool plain) {
  o.mean_shift.kernel = scene::meanShiftKernelFromString(kernel);
  if (!plain) return o;
  const bool cues = cmd->count("--cues") > 0;
  const TableTopOptions d = TableTopOptions::dissertation();
  if (cmd->count("--bandwidth") == 0) o.mean_shift.bandwidth = d.mean_shift.bandwidth;
  if (cmd->count("--color-edge") == 0) o.convex_merge.color_edge = d.convex_merge.color_edge;
  if (!cues && cmd->count("--convex-merge") == 0) o.convex_merge.enabled = false;
  if (!cues && cmd->count("--support-split") == 0) o.support_split.enabled = false;
  if (!cues && cmd->count("--container-merge") == 0) o.container_merge.enabled = false;
  if (cmd->count("--footprint-split") == 0) o.footprint_split.enabled = false;
  return o;
}

}  // namespace mop::cli
