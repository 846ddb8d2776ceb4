#pragma once
//! \file inhand_dataset.hpp
//! A mop dataset rendered on the in-hand rig (`mop synth inhand`, sec. 3.1, 3.3.1): the rig holds
//! each object of a set at area-uniform viewpoints of a band of the view sphere (solved to joint
//! configurations through the viewpoint → joint table) or at given joint configurations, and the
//! views are written in mop's dataset layout (docs/formats.md), one category per distinct
//! category of the set.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"
#include "mop/core/rng.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/inhand_rig.hpp"
#include "mop/sim/inhand_viewpoint.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::sim {

//! A band of the view sphere [deg]: elevation θ ∈ [theta_min, theta_max], azimuth φ ∈ [phi_min,
//! phi_max]. The defaults are the reachable region of the simulated sets (sec. 3.6).
struct ViewBand {
  double theta_min_deg = 0, theta_max_deg = 90;
  double phi_min_deg = 160, phi_max_deg = 270;
  void validate() const;
};

//! A viewpoint drawn area-uniformly from the band (cos θ uniform, then φ uniform).
Viewpoint sampleViewpoint(Rng& rng, const ViewBand& band);

struct InHandDatasetOptions {
  std::vector<std::string> objects;  //!< subset of the set's objects by name (empty: all)
  int viewpoints = 12;               //!< area-uniform viewpoints per object (ignored with `joints`)
  ViewBand band;
  //! Joint configurations [rad] to render instead of sampled viewpoints (each within the arm's
  //! limits; see readJointConfigurations).
  std::vector<Eigen::VectorXd> joints;
  std::uint64_t seed = 1;             //!< viewpoints, sensor noise and the joint table
  InHandRigOptions rig;               //!< grasp rotation, encoder and pixel noise, second eye
  std::size_t table_samples = 20000;  //!< joint samples of the viewpoint → joint table
  void validate() const;

  //! The flags of `mop synth inhand` (`objects`, `joints` and the grasp rotation have their own).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.viewpoints,
      field("--viewpoints", "viewpoints per object, area-uniform on the band").range(1, 10000));
    v(o.band.theta_min_deg, field("--theta-min", "lower elevation of the band [deg]"));
    v(o.band.theta_max_deg, field("--theta-max", "upper elevation of the band [deg]"));
    v(o.band.phi_min_deg, field("--phi-min", "lower azimuth of the band [deg]"));
    v(o.band.phi_max_deg, field("--phi-max", "upper azimuth of the band [deg]"));
    v(o.seed, field("--seed", "seed of viewpoints, noise and the joint table"));
    v(o.rig.encoder_noise_deg,
      field("--encoder-noise", "std. dev. of the reported joint angles [deg]"));
    v(o.rig.pixel_noise_sigma,
      field("--pixel-noise", "std. dev. of the colour noise [8-bit levels]"));
    v(o.table_samples, field("--table-samples", "joint samples of the viewpoint->joint table"));
  }
};

struct InHandDatasetSummary {
  std::string set;
  std::string out;
  std::size_t objects = 0;
  std::size_t views_written = 0;
  std::size_t views_skipped = 0;  //!< already complete on disk (resumed run)
  std::size_t triangles = 0;      //!< of the rig's last scene
  std::size_t viewpoints_solved = 0;
  double viewpoint_error_mean_deg = 0;  //!< over the solved viewpoints
  double viewpoint_error_max_deg = 0;
  //! {"set", "out", "objects", "views_written", "views_skipped", "triangles"} and, when
  //! viewpoints were solved, "viewpoint_error_mean_deg" / "viewpoint_error_max_deg".
  Json toJson() const;
};

//! Joint vectors [rad] of an n-joint arm from a JSON file, {"joints_deg": [[n numbers], …]} or a
//! bare list of such rows [deg]. IoError naming the file and the row for anything else.
std::vector<Eigen::VectorXd> readJointConfigurations(const std::string& path, std::size_t n);

//! The dataset instance name of a grasp rotation [deg], e.g. "grasp_x0_y0_z30".
std::string graspInstanceName(const Eigen::Vector3d& grasp_rotation_deg);

//! Renders the set on the in-hand rig and writes a mop dataset to `out_dir`. Every option and
//! the joint limits are checked, and the rig is created (UnavailableError without EGL), before
//! the first file is written. Views already complete on disk are skipped, so an interrupted run
//! resumes. `spec` is the set's JSON document, recorded in the dataset's description (used when
//! `set.spec` is null). Objects of one category become instances of it named after the object.
InHandDatasetSummary writeInHandDataset(const ObjectSet& set, const Json& spec,
                                        const std::string& out_dir,
                                        const InHandDatasetOptions& options,
                                        const ProgressOptions& progress = {});

//! Throws IoError unless `path` ends in .png, .jpg or .jpeg (the contact sheet's formats).
void checkContactSheetPath(const std::string& path);

//! A mosaic of the left-eye views of a dataset: one labelled strip of up to six views per
//! category, written atomically as .png or .jpg (IoError for another extension).
void writeInHandContactSheet(const std::string& dataset_dir, const std::string& path);

//! `mop synth inhand` as one call. Everything is checked before the first file is written.
struct InHandRun {
  InHandDatasetOptions options;  //!< viewpoints, band, seed, noise, table samples (objects,
                                 //!< grasp, stereo and joints come from the fields below)
  std::string set;               //!< preset name or mop-object-set JSON file
  std::string objects;           //!< comma-separated subset of the set's objects ("" = all)
  std::string joints_file;       //!< JSON {"joints_deg": [[10 angles], …]} to render instead
  std::string out;               //!< dataset folder ("" = none: --dump-set or --reachability)
  std::string dump_set;          //!< also write the object set as mop-object-set JSON
  std::string contact_sheet;     //!< also write a mosaic of the left-eye views
  Eigen::Vector3d grasp_deg = Eigen::Vector3d::Zero();  //!< about the hand's x, y, z [deg]
  bool stereo = true;                                   //!< render the second eye
  std::size_t reachability = 0;  //!< > 0: sample this many joint configurations first

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.set, field("--set",
                   "object set: boxes24, cups-dots, brown-cups, teaboxes, office8, or a "
                   "mop-object-set JSON file (required unless --reachability)"));
    v(o.objects, field("--objects", "comma-separated subset of the set's objects"));
    v(o.joints_file, field("--joints",
                           "JSON file {\"joints_deg\": [[10 angles], …]}: render these "
                           "configurations instead"));
    v(o.out, field("--out", "output dataset directory"));
    v(o.dump_set, field("--dump-set", "write the object set as mop-object-set JSON"));
    v(o.contact_sheet,
      field("--contact-sheet", "also write a mosaic of the left-eye views (.png or .jpg)"));
    v(o.reachability,
      field("--reachability",
            "sample N joint configurations and print the reachable part of the view sphere"));
  }
};

struct InHandRunResult {
  //! With `reachability`: the reachable part of the view sphere (sec. 3.6).
  std::optional<ReachabilityReport> reachability;
  //! The dataset written (with `out`), or {"set", "dump_set", "objects"} for a dump alone; null
  //! when only the reachability was asked for.
  Json summary;
};

//! Measures the reachability (when asked), then writes the dump and the dataset (when asked).
//! InvalidArgument: no set (unless only the reachability), neither `out` nor `dump_set`.
InHandRunResult runInHand(const InHandRun& run, const ProgressOptions& progress = {});

}  // namespace mop::sim
