#pragma once
// A seeded synthetic feature table for the classify tests: classes whose 2D descriptors separate
// some class pairs and whose 3D descriptors separate others, with per-object offsets (intra-class
// variation) and per-view noise, plus one bag-of-words column of local descriptors.

#include "mop/classify/feature_table.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/core/rng.hpp"

namespace mop::test {

struct SyntheticTableOptions {
  int classes = 4;
  int objects = 4;  // per class
  int views = 12;   // per object
  int dim = 6;
  double object_spread = 0.3;
  double view_noise = 0.35;
  bool with_bow = true;
  std::uint64_t seed = 1;
};

inline classify::FeatureTable syntheticTable(const SyntheticTableOptions& o) {
  using classify::DescriptorColumn;
  classify::FeatureTable t;
  t.source = "synthetic";
  t.columns = {DescriptorColumn{"a2d", "2d", false, o.dim, {}},
               DescriptorColumn{"b2d", "2d", false, o.dim, {}},
               DescriptorColumn{"a3d", "3d", false, o.dim, {}},
               DescriptorColumn{"b3d", "3d", false, o.dim, {}}};
  if (o.with_bow) t.columns.push_back(DescriptorColumn{"loc", "2d", true, 3, {}});
  Rng rng(o.seed);
  // 2D descriptors tell classes apart by (class / 2), 3D by (class % 2): each modality alone
  // confuses pairs of classes, together they separate all of them.
  auto centre = [&](int cls, bool is2d, int j) {
    const int code = is2d ? cls / 2 : cls % 2;
    return (j % 2 == code % 2 ? 1.0 : -1.0) * (1.0 + 0.2 * (cls % 3));
  };
  for (int c = 0; c < o.classes; ++c)
    for (int ob = 0; ob < o.objects; ++ob) {
      std::vector<double> offset(static_cast<std::size_t>(o.dim * 4));
      for (auto& x : offset) x = rng.normal(0, o.object_spread);
      for (int v = 0; v < o.views; ++v) {
        classify::ViewFeatures vf;
        vf.category = "class" + std::to_string(c);
        vf.instance = "obj" + std::to_string(ob);
        vf.view = v;
        vf.angle_deg = v * 360.0 / o.views;
        for (int k = 0; k < 4; ++k) {
          std::vector<float> f(static_cast<std::size_t>(o.dim));
          for (int j = 0; j < o.dim; ++j)
            f[static_cast<std::size_t>(j)] = static_cast<float>(
                centre(c, k < 2, j) + offset[static_cast<std::size_t>(k * o.dim + j)] +
                rng.normal(0, o.view_noise));
          vf.global.push_back(f);
          vf.local.emplace_back();
          vf.failed.push_back(false);
        }
        if (o.with_bow) {
          cv::Mat loc(20, 3, CV_32F);
          for (int r = 0; r < loc.rows; ++r)
            for (int j = 0; j < 3; ++j)
              loc.at<float>(r, j) =
                  static_cast<float>((j == c / 2 ? 2.0 : 0.0) + rng.normal(0, 0.5));
          vf.global.emplace_back();
          vf.local.push_back(loc);
          vf.failed.push_back(false);
        }
        t.views.push_back(std::move(vf));
      }
    }
  return t;
}

// A coarse, fast protocol for the tests (coarse grid, 3 folds, one small MLP candidate).
inline classify::ProtocolOptions quickProtocolOptions() {
  classify::ProtocolOptions o;
  o.bank.grid.log2c_step = o.bank.grid.log2g_step = 4;
  o.bank.grid.fine = false;
  o.bank.grid.folds = 3;
  o.bank.oof_folds = 3;
  o.fusion.candidates = {{4}};
  o.fusion.mlp.max_iterations = 200;
  return o;
}

}  // namespace mop::test
