// mop scene --model: candidates labelled by a composite classifier (mop::classify) trained in
// the test on candidate views of real mOSD scenes (class "box": the box subset, class
// "cylinder": the cylinder subset), with two quick global descriptors (colour histogram, D2).

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <filesystem>

#include "mop/classify/model_file.hpp"
#include "mop/classify/view_classifier.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/scene/candidate_view.hpp"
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
      for (const auto& v : candidateDescriptors(loadCloud("learn" + std::to_string(n) + ".pcd"), d)) {
        for (int k = 0; k < 2; ++k) rows[k].emplace_back(v[k].ptr<float>(0), v[k].ptr<float>(0) + v[k].cols);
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
    const auto r = test::runMop("-q scene " + test::sharedData("mosd/learn/" + name) +
                                " --model " + model + " --json --out " + tmp.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json j = Json::parse(r.out);
    EXPECT_EQ(j["mode"], "2d+3d");
    const CloudXYZRGBA cloud = loadCloud(name);
    const auto expected = candidateDescriptors(cloud, d);
    ASSERT_EQ(j["candidates"].size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const Json& c = j["candidates"][k];
      const classify::Prediction p =
          m.classifier.predict("2d+3d", {expected[k][0].ptr<float>(0), expected[k][1].ptr<float>(0)});
      EXPECT_EQ(c["label"], ts.class_names[static_cast<std::size_t>(p.label)]) << name << " #" << k;
      EXPECT_NEAR(c["confidence"].get<double>(), p.confidence, 1e-5);
      EXPECT_GE(c["confidence"].get<double>(), -1.0);
      EXPECT_LE(c["confidence"].get<double>(), 1.0);
      EXPECT_EQ(c["scores"].size(), 2u);
      right += c["label"] == truth;
      ++total;
    }
    // The annotated image (Fig. 23) is written beside the JSON.
    const std::string png = tmp.path() + "/" + fs::path(name).stem().string() + "_scene.png";
    ASSERT_TRUE(fs::exists(png));
  }
  // Informative only (9 candidates, two crude descriptors): not asserted.
  std::cout << "held-out candidates labelled with their scene's class: " << right << " / "
            << total << "\n";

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
