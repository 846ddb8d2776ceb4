#include "mop/classify/peers.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/classify/protocol.hpp"
#include "mop/core/error.hpp"
#include "mop/learn/knn.hpp"
#include "synthetic_table.hpp"

using namespace mop;
using namespace mop::classify;

namespace {

// A range view rendered analytically: a camera (fx = fy = 200 px, 160 × 160) looking at a
// sphere (radius r) or a square plate facing the camera tilted by 30° about x (side 2r), centred
// at depth z [m]. Points in the camera frame, mask = surface hit.
features::ObjectView analyticView(bool sphere, double r, double z) {
  const int w = 160;
  const double f = 200, c = 79.5;
  features::ObjectView v;
  v.color = cv::Mat(w, w, CV_8UC3, cv::Scalar(128, 128, 128));
  v.points = cv::Mat(w, w, CV_32FC3, cv::Scalar::all(std::nan("")));
  v.mask = cv::Mat(w, w, CV_8U, cv::Scalar(0));
  const Eigen::Vector3d centre(0, 0, z);
  const double tilt = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d n(0, std::sin(tilt), -std::cos(tilt));  // plate normal (towards camera)
  const Eigen::Vector3d u(1, 0, 0), t = n.cross(u);
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d d = Eigen::Vector3d((x - c) / f, (y - c) / f, 1.0).normalized();
      double s = -1;
      if (sphere) {  // |s d − centre|² = r²
        const double b = d.dot(centre), disc = b * b - (centre.squaredNorm() - r * r);
        if (disc >= 0) s = b - std::sqrt(disc);
      } else {
        s = n.dot(centre) / n.dot(d);
        const Eigen::Vector3d q = s * d - centre;
        if (std::abs(q.dot(u)) > r || std::abs(q.dot(t)) > r) s = -1;
      }
      if (s <= 0) continue;
      const Eigen::Vector3d p = s * d;
      v.points.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                               static_cast<float>(p.z()));
      v.mask.at<std::uint8_t>(y, x) = 255;
    }
  return v;
}

}  // namespace

TEST(Peers, DescriptorsHaveThePclDimensionsAndAreFinite) {
  const auto esf = pclEsfDescriptor(), vfh = pclVfhDescriptor();
  EXPECT_EQ(esf.name, "pcl_esf");
  EXPECT_EQ(esf.dim(), 640);
  EXPECT_EQ(vfh.dim(), 308);
  EXPECT_EQ(esf.modality, features::Modality::k3D);
  const auto view = analyticView(true, 0.05, 0.6);
  for (const auto& d : {esf, vfh}) {
    const std::vector<float> h = d.global->compute(view);
    ASSERT_EQ(static_cast<int>(h.size()), d.dim());
    double sum = 0;
    for (float x : h) {
      EXPECT_TRUE(std::isfinite(x));
      EXPECT_GE(x, 0.0f);
      sum += x;
    }
    EXPECT_GT(sum, 0.0) << d.name;
  }
  // No object points: a defined all-zero vector, never NaN.
  features::ObjectView empty = view;
  empty.mask.setTo(0);
  for (const auto& d : {esf, vfh})
    for (float x : d.global->compute(empty)) EXPECT_EQ(x, 0.0f);
  EXPECT_EQ(esf.options["min_points"], 10);
  PclVfhOptions bad;
  bad.voxel_m = 0;
  EXPECT_THROW(pclVfhDescriptor(bad), InvalidArgument);
}

TEST(Peers, NearestShapeUnderEachPeerDescriptorIsTheSameShape) {
  // Train on a sphere and a plate at 0.6 m; a larger sphere and plate farther away must each
  // be nearest (χ² for VFH as in PCL's recipe, L2 for ESF) to their own shape.
  for (const auto& d : {pclEsfDescriptor(), pclVfhDescriptor()}) {
    learn::FeatureMatrix train(2, d.dim()), test(2, d.dim());
    const auto put = [&](learn::FeatureMatrix& m, int row, const std::vector<float>& h) {
      for (int j = 0; j < d.dim(); ++j) m(row, j) = h[static_cast<std::size_t>(j)];
    };
    put(train, 0, d.global->compute(analyticView(true, 0.05, 0.6)));
    put(train, 1, d.global->compute(analyticView(false, 0.05, 0.6)));
    put(test, 0, d.global->compute(analyticView(true, 0.06, 0.7)));
    put(test, 1, d.global->compute(analyticView(false, 0.06, 0.7)));
    learn::KnnOptions ko;
    ko.distance = d.name == "pcl_vfh" ? learn::KnnDistance::kChiSquare : learn::KnnDistance::kL2;
    const auto knn = learn::KnnClassifier::train(train, {0, 1}, ko);
    EXPECT_EQ(knn.predict(test), (std::vector<int>{0, 1})) << d.name;
  }
}

namespace {
// A peer table for the synthetic table: pcl_esf carries seeded noise (no class information),
// pcl_vfh the 2D+3D columns concatenated (separating all classes).
FeatureTable peerTableOf(const FeatureTable& t) {
  FeatureTable p;
  p.source = "synthetic peers";
  const int dim = t.columns[0].dim;
  p.columns = {DescriptorColumn{kPeerEsf, "3d", false, 2 * dim, {}},
               DescriptorColumn{kPeerVfh, "3d", false, 4 * dim, {}}};
  Rng rng(9);
  for (const auto& v : t.views) {
    ViewFeatures pv;
    pv.category = v.category;
    pv.instance = v.instance;
    pv.view = v.view;
    std::vector<float> esf(static_cast<std::size_t>(2 * dim));
    for (auto& x : esf) x = static_cast<float>(rng.normal());
    std::vector<float> vfh;
    for (int k = 0; k < 4; ++k)
      vfh.insert(vfh.end(), v.global[static_cast<std::size_t>(k)].begin(),
                 v.global[static_cast<std::size_t>(k)].end());
    // χ² needs non-negative histograms: shift.
    for (auto& x : vfh) x += 10.0f;
    pv.global = {esf, vfh};
    pv.local.resize(2);
    pv.failed = {false, false};
    p.views.push_back(std::move(pv));
  }
  return p;
}

PeerOptions quickPeerOptions() {
  PeerOptions o;
  o.svm.grid.log2c_step = o.svm.grid.log2g_step = 4;
  o.svm.grid.fine = false;
  o.svm.grid.folds = 3;
  return o;
}
}  // namespace

TEST(Peers, RunOnTheProtocolsSplitsAndMatchWhatTheirDescriptorsSeparate) {
  test::SyntheticTableOptions so;
  so.with_bow = false;
  so.view_noise = 0.2;
  const FeatureTable t = test::syntheticTable(so);
  const FeatureTable peers = peerTableOf(t);
  SplitOptions sp;
  sp.train_objects = 3;
  const Split split = makeSplit(t, {}, sp, 4);
  const PeerSplitResult r = runPeerSplit(t, peers, split, quickPeerOptions(), 4);
  ASSERT_EQ(r.peer.count("pcl_esf_svm"), 1u);
  ASSERT_EQ(r.peer.count("pcl_vfh_knn"), 1u);
  // The ESF column is noise: chance level (25 % for 4 classes); VFH sees everything.
  EXPECT_LT(r.peer.at("pcl_esf_svm").normalizedAccuracy(), 0.6);
  EXPECT_GT(r.peer.at("pcl_vfh_knn").normalizedAccuracy(), 0.9);
  EXPECT_DOUBLE_EQ(r.peer.at("pcl_vfh_knn").total(), static_cast<double>(split.test_views.size()));

  // The protocol reports them per split beside ours.
  ProtocolOptions po;
  po.split = sp;
  po.splits = 2;
  po.bank = quickPeerOptions().svm;
  po.bank.oof_folds = 3;
  po.fusion.candidates = {{4}};
  po.fusion.mlp.max_iterations = 200;
  const ProtocolReport rep = runProtocol(t, po, nullptr, &peers);
  ASSERT_EQ(rep.peer_accuracy.count("pcl_vfh_knn"), 1u);
  EXPECT_EQ(rep.peer_accuracy.at("pcl_vfh_knn").n, 2);
  EXPECT_TRUE(rep.toJson()["peers"]["pcl_esf_svm"].contains("per_class"));
  EXPECT_NE(rep.accuracyCsv().find("peer,pcl_vfh_knn,"), std::string::npos);

  // A peer table without one of the split's views: DataError naming the view.
  FeatureTable missing = peers;
  const auto& v0 = t.views[static_cast<std::size_t>(split.test_views[0])];
  missing.views.erase(std::remove_if(missing.views.begin(), missing.views.end(),
                                     [&](const ViewFeatures& v) {
                                       return v.category == v0.category &&
                                              v.instance == v0.instance && v.view == v0.view;
                                     }),
                      missing.views.end());
  try {
    runPeerSplit(t, missing, split, quickPeerOptions(), 4);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(v0.category + "/" + v0.instance), std::string::npos)
        << e.what();
  }
}
