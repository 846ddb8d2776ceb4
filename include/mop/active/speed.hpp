#pragma once
//! \file speed.hpp
//! Timing of one recognition iteration at the dissertation's settings (sec. 3.6: 150 particles
//! per object, 300 planning particles, recursive raster to ±1°) as the number of objects grows:
//! filter update, variance planning and expected-entropy planning, on a synthetic memory of the
//! rig's feature size (`mop bench active`; bench/bench_active.cpp runs the same pieces under
//! Google Benchmark).

#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"

namespace mop::active {

struct SpeedOptions {
  std::vector<int> objects{24, 100, 1000};  //!< first entry: the headline figures
  int particles_per_object = 150;
  int planning_particles = 300;
  int keyframes_per_object = 110;  //!< as learned on the rig (120 exploration views)
  int feature_dim = 100;           //!< 10 × 10 a*b* histogram
  int repeats = 10;                //!< timed calls per figure (the median is reported)
  //! Entropy planning is timed up to this many objects (it does not depend on K beyond the
  //! planning particles; timing it at 1000 objects only costs time).
  int entropy_max_objects = 1000;
  std::uint64_t seed = 42;
  void validate() const;

  //! The flags of `mop bench active`.
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.objects, field("--objects", "object counts (the first gives the headline figures)"));
    v(o.repeats, field("--repetitions", "timed calls per figure (median reported)").range(1, 1000));
  }
};

struct SpeedRow {
  int objects = 0;
  double update_ms = 0;
  double variance_planning_ms = 0;
  double entropy_planning_ms = 0;  //!< 0 when not timed
  int candidates = 0;              //!< candidate actions rated per plan
  double memory_mb = 0;            //!< view estimate map + keyframes + particles
  double tail_dof = 0;             //!< the observation tail ν the filter learned (0 = Gaussian)
};

struct SpeedReport {
  SpeedOptions options;
  std::vector<SpeedRow> rows;
  //! {"objects", "particles_per_object", "planning_particles", "update_ms",
  //! "variance_planning_ms", "entropy_planning_ms", "candidates", "scaling": [...]}.
  Json toJson() const;
  //! A table with a row per object count (update, variance and entropy planning ms,
  //! candidates, memory MB).
  std::string table() const;
};

SpeedReport measureSpeed(const SpeedOptions& options = {});

}  // namespace mop::active
