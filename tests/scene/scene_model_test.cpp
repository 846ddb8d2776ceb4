// mop scene --model: candidates labelled by a composite classifier (mop::classify) trained in
// the test on candidate views of real mOSD scenes (class "box": the box subset, class
// "cylinder": the cylinder subset), with two quick global descriptors (colour histogram, D2).

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "mop/classify/model_file.hpp"
#include "mop/classify/view_classifier.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/io/pcd.hpp"
#include "mop/scene/candidate_view.hpp"
#include "mop/scene/segmentation_eval.hpp"
#include "mop/scene/table_top.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::scene;
namespace fs = std::filesystem;

namespace {

CloudXYZRGBA loadCloud(const std::string& name) {
  CloudXYZRGBA c;
  const std::string path = test::sharedData("mosd/learn/" + name);
  EXPECT_EQ(pcl::io::loadPCDFile(path, c), 0) << path;
  return c;
}

// Candidate views of a cloud: descriptor rows.
std::vector<std::vector<cv::Mat>> candidateDescriptors(
    const CloudXYZRGBA& cloud, const std::vector<features::DescriptorInstance>& d) {
  const TableTopScene s = segmentTableTop(cloud);
  const PinholeCamera cam = estimateCamera(cloud);
  std::vector<std::vector<cv::Mat>> out;
  for (std::size_t k = 0; k < s.candidates.size(); ++k)
    out.push_back(features::computeDescriptors(
        classify::toObjectView(makeCandidateView(cloud, cam, s.candidates[k]), 1 + k), d));
  return out;
}

}  // namespace

TEST(SceneModel, CandidatesLabelledByATrainedModel) {
  MOP_REQUIRE_SHARED_DATA();
  const auto registry = features::builtinRegistry();
  const std::vector<features::DescriptorInstance> d = {registry.create("color"),
                                                       registry.create("d2")};
  classify::TrainingSet ts;
  ts.class_names = {"box", "cylinder"};
  std::vector<std::vector<float>> rows[2];
  int group = 0;
  const std::vector<std::pair<int, std::vector<int>>> train = {{0, {0, 1, 2, 3, 5, 6}},
                                                               {1, {33, 34, 35, 39, 40, 43}}};
  for (const auto& [label, clouds] : train)
    for (int n : clouds)
      for (const auto& v :
           candidateDescriptors(loadCloud("learn" + std::to_string(n) + ".pcd"), d)) {
        for (int k = 0; k < 2; ++k)
          rows[k].emplace_back(v[k].ptr<float>(0), v[k].ptr<float>(0) + v[k].cols);
        ts.labels.push_back(label);
        ts.groups.push_back(group++);  // every candidate its own object
      }
  ASSERT_GE(ts.labels.size(), 12u);
  classify::ModelFile m;
  std::map<std::string, std::string> modality;
  for (int k = 0; k < 2; ++k) {
    ts.descriptor_names.push_back(d[k].name);
    modality[d[k].name] = d[k].modality == features::Modality::k2D ? "2d" : "3d";
    classify::FeatureMatrix f(static_cast<Eigen::Index>(rows[k].size()), d[k].dim());
    for (std::size_t i = 0; i < rows[k].size(); ++i)
      for (int j = 0; j < d[k].dim(); ++j) f(static_cast<Eigen::Index>(i), j) = rows[k][i][j];
    ts.features.push_back(f);
    classify::DescriptorColumn col;
    col.name = d[k].name;
    col.modality = modality[d[k].name];
    col.dim = d[k].dim();
    col.options = d[k].options;
    m.columns.push_back(col);
    m.vocabularies.emplace_back();
  }
  classify::SvmBankOptions bo;
  bo.grid.log2c_step = bo.grid.log2g_step = 4;
  bo.grid.fine = false;
  bo.grid.folds = bo.oof_folds = 3;
  classify::FusionOptions fo;
  fo.candidates = {{2}, {4}};
  fo.mlp.max_iterations = 200;
  m.classifier = classify::CompositeClassifier::train(ts, modality, {}, bo, fo);
  TempDir tmp("mop_scene_model");
  const std::string model = tmp.path() + "/model.mop";
  classify::saveModel(model, m);

  // Held-out scenes through the CLI; the JSON label is the library's prediction of the same view.
  int right = 0, total = 0;
  for (const auto& [truth, name] : std::vector<std::pair<std::string, std::string>>{
           {"box", "learn10.pcd"}, {"cylinder", "learn36.pcd"}}) {
    const auto r = test::runMop("-q scene " + test::sharedData("mosd/learn/" + name) + " --model " +
                                model + " --json --out " + tmp.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json j = Json::parse(r.out);
    EXPECT_EQ(j["mode"], "2d+3d");
    const CloudXYZRGBA cloud = loadCloud(name);
    const auto expected = candidateDescriptors(cloud, d);
    ASSERT_EQ(j["candidates"].size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const Json& c = j["candidates"][k];
      const classify::Prediction p = m.classifier.predict(
          "2d+3d", {expected[k][0].ptr<float>(0), expected[k][1].ptr<float>(0)});
      EXPECT_EQ(c["label"], ts.class_names[static_cast<std::size_t>(p.label)]) << name << " #" << k;
      EXPECT_NEAR(c["confidence"].get<double>(), p.confidence, 1e-5);
      EXPECT_GE(c["confidence"].get<double>(), -1.0);
      EXPECT_LE(c["confidence"].get<double>(), 1.0);
      EXPECT_EQ(c["scores"].size(), 2u);
      // Calibrated probabilities: the library's, a distribution whose argmax is the label.
      ASSERT_EQ(c["probabilities"].size(), 2u);
      double sum = 0;
      for (std::size_t cl = 0; cl < 2; ++cl) {
        const double pc = c["probabilities"][ts.class_names[cl]].get<double>();
        EXPECT_NEAR(pc, p.probabilities[cl], 1e-5);
        sum += pc;
      }
      EXPECT_NEAR(sum, 1.0, 1e-5);
      EXPECT_GE(c["probabilities"][c["label"].get<std::string>()].get<double>(), 0.5);
      right += c["label"] == truth;
      ++total;
    }
    // The annotated image (Fig. 23) is written beside the JSON.
    const std::string png = tmp.path() + "/" + fs::path(name).stem().string() + "_scene.png";
    ASSERT_TRUE(fs::exists(png));
  }
  // Informative only (9 candidates, two crude descriptors): not asserted.
  std::cout << "held-out candidates labelled with their scene's class: " << right << " / " << total
            << "\n";

  // Bad input: a missing or foreign model is exit 1 naming the file, nothing on stdout; an
  // unknown mode is exit 2; an unorganized cloud cannot be classified (exit 1).
  const std::string cloud = test::sharedData("mosd/learn/learn10.pcd");
  auto r = test::runMop("-q scene " + cloud + " --model " + tmp.path() + "/none.mop --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("none.mop"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  writeTextAtomic(tmp.path() + "/foreign.mop", "not a model");
  r = test::runMop("-q scene " + cloud + " --model " + tmp.path() + "/foreign.mop --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("foreign.mop"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = test::runMop("-q scene " + cloud + " --model " + model + " --mode 4d --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("4d"), std::string::npos) << r.err;
  r = test::runMop("-q scene " + test::sharedData("pcl-scenes/milk_color.pcd") + " --model " +
                   model + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("unorganized"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

// End to end, everything synthetic and seeded: a model trained on Kinect-rendered turntable views
// of boxes and cylinders labels the objects of rendered table-top scenes of the same objects
// (other poses, lights and noise), read back as PCD clouds like the real ones. Also checks that
// the Kinect views go through the same descriptor code as a real frame: the training views are
// read by `mop features` from the dataset, the scene candidates by `mop scene` from the cloud.
TEST(SceneModel, SyntheticSceneOfKnownObjectsIsLabelledEndToEnd) {
  TempDir tmp("mop_scene_e2e");
  const std::string set = tmp.path() + "/set.json";
  writeTextAtomic(set, R"({"format": "mop-object-set", "version": 1, "name": "bc", "objects": [
    {"name": "box_a", "category": "box", "parts": [{"box": {"size": [0.09, 0.07, 0.18]},
      "transform": {"translation": [0, 0, 0.09]}, "material": {"color": [0.8, 0.2, 0.1]}}]},
    {"name": "box_b", "category": "box", "parts": [{"box": {"size": [0.12, 0.05, 0.10]},
      "transform": {"translation": [0, 0, 0.05]}, "material": {"color": [0.2, 0.5, 0.8]}}]},
    {"name": "box_c", "category": "box", "parts": [{"box": {"size": [0.07, 0.07, 0.14]},
      "transform": {"translation": [0, 0, 0.07]}, "material": {"color": [0.9, 0.8, 0.3]}}]},
    {"name": "cyl_a", "category": "cylinder", "parts": [{"cylinder": {"radius": 0.035, "height": 0.12},
      "material": {"color": [0.3, 0.7, 0.3]}}]},
    {"name": "cyl_b", "category": "cylinder", "parts": [{"cylinder": {"radius": 0.045, "height": 0.16},
      "material": {"color": [0.7, 0.3, 0.6]}}]},
    {"name": "cyl_c", "category": "cylinder", "parts": [{"cylinder": {"radius": 0.03, "height": 0.09},
      "material": {"color": [0.85, 0.85, 0.8]}}]}
  ]})");
  const std::string ds = tmp.path() + "/ds", feats = tmp.path() + "/f.mopfeat",
                    model = tmp.path() + "/m.mop", tt = tmp.path() + "/tt";
  auto r =
      test::runMop("-q synth turntable --set " + set + " --views 8 --sensor kinect " +
                   "--randomize lighting,distance,elevation,background,noise --seed 3 --out " + ds);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runMop("-q features " + ds + " --descriptors d2,shape_index,depth_buffer --out " +
                   feats);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runMop("-q train " + feats + " --quick --mlp-bags 4 --out " + model);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runMop("-q synth tabletop --scenes 3 --kind boxes --set " + set + " --seed 5 --out " +
                   tt);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json truth = readJsonFile(tt + "/dataset.json");
  std::map<std::string, std::string> category = {{"box_a", "box"},      {"box_b", "box"},
                                                 {"box_c", "box"},      {"cyl_a", "cylinder"},
                                                 {"cyl_b", "cylinder"}, {"cyl_c", "cylinder"}};
  int matched = 0, right = 0;
  std::vector<double> p_right, p_wrong;  // the probability of the given label
  for (const auto& sc : truth["scenes"]) {
    const std::string pcd = tt + "/" + sc["file"].get<std::string>();
    r = test::runMop("-q scene " + pcd + " --model " + model + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json j = Json::parse(r.out);
    // Truth per candidate: the object holding most of its points. The CLI's candidates are the
    // library's segmentation of the same cloud (same order, same point counts).
    const io::LabelledCloud lc = io::readPcd(pcd);
    const TableTopScene seg = segmentTableTop(*lc.cloud);
    ASSERT_EQ(j["candidates"].size(), seg.candidates.size()) << pcd;
    std::map<std::uint32_t, std::string> name_of_label;
    for (const auto& o : sc["objects"]) name_of_label[o["label"].get<std::uint32_t>()] = o["name"];
    for (std::size_t k = 0; k < seg.candidates.size(); ++k) {
      const Json& c = j["candidates"][k];
      ASSERT_EQ(c["points"].get<std::size_t>(), seg.candidates[k].indices.size());
      std::map<std::uint32_t, int> votes;
      for (const int i : seg.candidates[k].indices) ++votes[lc.labels[static_cast<std::size_t>(i)]];
      const auto major =
          std::max_element(votes.begin(), votes.end(),
                           [](const auto& x, const auto& y) { return x.second < y.second; });
      if (!name_of_label.count(major->first) ||
          major->second < 0.5 * static_cast<double>(seg.candidates[k].indices.size()))
        continue;  // mostly table or background: no object to name
      ++matched;
      const bool ok = c["label"] == category.at(name_of_label.at(major->first));
      right += ok;
      (ok ? p_right : p_wrong).push_back(c["probabilities"][c["label"].get<std::string>()]);
      double sum_p = 0;
      for (const auto& [cls, p] : c["probabilities"].items()) sum_p += p.get<double>();
      EXPECT_NEAR(sum_p, 1.0, 1e-5);
    }
  }
  std::cout << "synthetic scene candidates labelled right: " << right << " / " << matched << "\n";
  ASSERT_GE(matched, 6);
  EXPECT_GE(right, 0.7 * matched) << right << " / " << matched;
  // The model knows when it is unsure: its wrong labels come with lower probabilities.
  const auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x / static_cast<double>(v.size());
    return m;
  };
  if (!p_wrong.empty()) {
    EXPECT_LT(mean(p_wrong), mean(p_right));
  }

  // The whole pipeline timed per stage on the same clouds (mop bench scene --model).
  const std::string scene0 = tt + "/" + truth["scenes"][0]["file"].get<std::string>();
  r = test::runMop("-q bench scene " + scene0 + " --model " + model + " --repetitions 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json b = Json::parse(r.out)["pipeline"];
  double stage_sum = 0;
  for (const char* st :
       {"plane", "roi", "cluster", "candidates", "camera", "views", "descriptors", "classify"}) {
    ASSERT_TRUE(b["stages"].contains(st)) << st;
    EXPECT_GE(b["stages"][st].get<double>(), 0.0) << st;
    stage_sum += b["stages"][st].get<double>();
  }
  EXPECT_GT(b["stages"]["descriptors"].get<double>(), 0.0);
  EXPECT_LE(stage_sum, 1.05 * b["total_ms"].get<double>() + 0.5);
  EXPECT_EQ(b["per_cloud"][0]["candidates"].get<std::size_t>(),
            Json::parse(test::runMop("-q scene " + scene0 + " --json").out)["candidates"].size());
  // The descriptors stage split by descriptor: one entry per descriptor of the model (d2,
  // shape_index, depth_buffer above), each part of the stage (their sum within the stage's time,
  // which also holds the loop around them); one cloud, so the per-cloud figures are the averaged
  // ones.
  const Json& per = b["per_cloud"][0];
  double descriptor_sum = 0;
  for (const char* d : {"d2", "shape_index", "depth_buffer"}) {
    ASSERT_TRUE(b["descriptors"].contains(d)) << d;
    EXPECT_GT(b["descriptors"][d].get<double>(), 0.0) << d;
    EXPECT_DOUBLE_EQ(per["descriptors"][d].get<double>(), b["descriptors"][d].get<double>()) << d;
    descriptor_sum += b["descriptors"][d].get<double>();
  }
  EXPECT_EQ(b["descriptors"].size(), 3u);
  EXPECT_LE(descriptor_sum, b["stages"]["descriptors"].get<double>() * 1.0001 + 1e-3);
  for (const char* st : {"plane", "cluster", "descriptors"})
    EXPECT_DOUBLE_EQ(per["stages"][st].get<double>(), b["stages"][st].get<double>()) << st;
  r = test::runMop("-q bench scene " + scene0 + " --model " + tmp.path() + "/missing.mop --json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("missing.mop"), std::string::npos) << r.err;
}
