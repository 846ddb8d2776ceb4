// segment::runInHandExperiment: the loop over a source's groups and views, the scores and
// their summary, the tiles and the JSON document, checked against the views' own scores,
// analytic summaries and sources whose truth makes the IoU known.

#include "mop/segment/inhand_experiment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <numeric>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::segment;

namespace {

// The procedural source, with the calls it gets recorded and the samples optionally changed.
class RecordingSource : public InHandSampleSource {
 public:
  std::function<void(InHandSample&)> edit;
  std::vector<std::pair<std::size_t, std::uint64_t>> begun;  // (group, seed)
  std::vector<int> begun_views, sampled;
  std::optional<RenderedSourceInfo> info;

  std::string name() const override { return "recording"; }
  std::vector<std::string> groups() const override { return inner_.groups(); }
  void beginGroup(std::size_t group, std::uint64_t seed, int views) override {
    begun.emplace_back(group, seed);
    begun_views.push_back(views);
    inner_.beginGroup(group, seed, views);
  }
  InHandSample sample(int v) override {
    sampled.push_back(v);
    InHandSample x = inner_.sample(v);
    if (edit) edit(x);
    return x;
  }
  std::string note() const override { return "test"; }
  std::optional<RenderedSourceInfo> rendered() const override { return info; }

 private:
  SyntheticInHandSource inner_;
};

InHandExperimentOptions smallRun(int views = 2) {
  InHandExperimentOptions o;
  o.views = views;
  o.seed = 11;
  o.examples = 0;
  return o;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

std::vector<double> ious(const InHandExperimentResult& r) {
  std::vector<double> out;
  for (const auto& v : r.views) out.push_back(v.iou);
  return out;
}

}  // namespace

TEST(InHandSummary, AnalyticValues) {
  InHandScores s;
  s.iou = {0.2, 0.95, 0.5, 0.9};
  s.ms = {1, 2, 3, 6};
  s.failed = 1;
  const InHandSummary m = summarize(s);
  EXPECT_EQ(m.views, 4u);
  EXPECT_EQ(m.failed, 1);
  EXPECT_DOUBLE_EQ(m.mean_iou, (0.2 + 0.95 + 0.5 + 0.9) / 4);
  EXPECT_DOUBLE_EQ(m.median_iou, 0.9);  // the upper median of an even count
  EXPECT_DOUBLE_EQ(m.min_iou, 0.2);
  EXPECT_DOUBLE_EQ(m.fraction_iou_ge_0_9, 0.5);  // 0.9 itself counts
  EXPECT_DOUBLE_EQ(m.mean_ms, 3.0);
  EXPECT_FALSE(m.mean_iou_ignoring_robot);
  EXPECT_FALSE(m.toJson().contains("mean_iou_ignoring_robot"));
  s.iou_no_robot = {1.0, 0.5};
  EXPECT_DOUBLE_EQ(*summarize(s).mean_iou_ignoring_robot, 0.75);

  const Json none = summarize(InHandScores{}).toJson();
  EXPECT_EQ(none, Json({{"views", 0}, {"failed", 0}}));  // no means of nothing
}

TEST(InHandExperiment, RunsEveryViewOfEveryGroupInOrder) {
  RecordingSource src;
  const InHandExperimentResult r = runInHandExperiment(smallRun(3), src, {true});
  const std::vector<std::pair<std::size_t, std::uint64_t>> begun{{0, 11}, {1, 11}, {2, 11}};
  EXPECT_EQ(src.begun, begun);
  EXPECT_EQ(src.begun_views, std::vector<int>(3, 3));
  EXPECT_EQ(src.sampled, (std::vector<int>{0, 1, 2, 0, 1, 2, 0, 1, 2}));
  ASSERT_EQ(r.views.size(), 9u);
  EXPECT_EQ(r.all.views, 9u);
  ASSERT_EQ(r.groups.size(), 3u);
  for (const std::string& g : src.groups()) {
    ASSERT_TRUE(r.groups.count(g)) << g;
    EXPECT_EQ(r.groups.at(g).views, 3u);
    EXPECT_DOUBLE_EQ(r.box_size_m.at(g), 0.19);  // the procedural source's default edge
  }
  EXPECT_EQ(r.source, "recording");
  EXPECT_EQ(r.note, "test");
}

// The summary is that of the per-view scores; with equal views per group, the overall mean is
// the mean of the group means.
TEST(InHandExperiment, SummariesAreThoseOfTheViews) {
  RecordingSource src;
  const InHandExperimentResult r = runInHandExperiment(smallRun(3), src, {true});
  const std::vector<double> v = ious(r);
  EXPECT_NEAR(r.all.mean_iou, mean(v), 1e-12);
  EXPECT_DOUBLE_EQ(r.all.min_iou, *std::min_element(v.begin(), v.end()));
  double group_means = 0;
  for (const auto& [name, s] : r.groups) group_means += s.mean_iou / 3.0;
  EXPECT_NEAR(r.all.mean_iou, group_means, 1e-12);
  int failed = 0;
  for (const auto& x : r.views) {
    EXPECT_GE(x.iou, 0.0);
    EXPECT_LE(x.iou, 1.0);
    EXPECT_GT(x.truth_pixels, 0);
    failed += x.ok ? 0 : 1;
  }
  EXPECT_EQ(r.all.failed, failed);
  // The procedural scenes are easy (mean IoU well above chance, docs/segment.md).
  EXPECT_GT(r.all.mean_iou, 0.6);
}

// Robot truth that covers nothing leaves both masks as they are (the robot-free IoU is the
// IoU); robot truth that covers everything leaves two empty masks (IoU 1 by definition).
TEST(InHandExperiment, RobotFreeIouFollowsTheRobotTruth) {
  RecordingSource none;
  none.edit = [](InHandSample& x) { x.robot_truth = cv::Mat::zeros(x.truth.size(), CV_8UC1); };
  const InHandExperimentResult a = runInHandExperiment(smallRun(), none, {true});
  ASSERT_TRUE(a.all.mean_iou_ignoring_robot);
  EXPECT_DOUBLE_EQ(*a.all.mean_iou_ignoring_robot, a.all.mean_iou);

  RecordingSource all;
  all.edit = [](InHandSample& x) { x.robot_truth = cv::Mat(x.truth.size(), CV_8UC1, 255); };
  const InHandExperimentResult b = runInHandExperiment(smallRun(), all, {true});
  EXPECT_DOUBLE_EQ(*b.all.mean_iou_ignoring_robot, 1.0);
  EXPECT_EQ(ious(a), ious(b));  // the robot truth does not reach the segmenter

  RecordingSource plain;
  EXPECT_FALSE(runInHandExperiment(smallRun(), plain, {true}).all.mean_iou_ignoring_robot);
}

// A truth covering the whole image makes the IoU the mask's share of the image, at most the
// outer box's share; an empty truth gives 0 unless the mask is empty too.
TEST(InHandExperiment, IouAgainstWholeImageTruthIsTheMaskShare) {
  RecordingSource whole;
  whole.edit = [](InHandSample& x) { x.truth = cv::Mat(x.truth.size(), CV_8UC1, 255); };
  const InHandExperimentResult r = runInHandExperiment(smallRun(), whole, {true});
  for (const auto& v : r.views) {
    EXPECT_EQ(v.truth_pixels, 320 * 240);
    EXPECT_GE(v.iou, 0.0);
    EXPECT_LT(v.iou, 0.5);  // the object fills a fraction of the 320×240 image
  }
  EXPECT_GT(r.all.mean_iou, 0.0);
}

TEST(InHandExperiment, SameSeedSameScores) {
  RecordingSource a, b, c;
  const InHandExperimentResult ra = runInHandExperiment(smallRun(), a, {true});
  const InHandExperimentResult rb = runInHandExperiment(smallRun(), b, {true});
  InHandExperimentOptions other = smallRun();
  other.seed = 12;
  const InHandExperimentResult rc = runInHandExperiment(other, c, {true});
  EXPECT_EQ(ious(ra), ious(rb));
  EXPECT_NE(ious(ra), ious(rc));
}

// Example tiles: image + cut-out (2 × 320 wide), the first views of each group up to
// `examples`; worst views: example tile + three maps (5 × 320 wide), 5 per page.
TEST(InHandExperiment, ExampleTilesAndWorstPages) {
  RecordingSource src;
  InHandExperimentOptions o = smallRun(2);
  o.examples = 4;
  o.worst = 6;
  const InHandExperimentResult r = runInHandExperiment(o, src, {true});
  EXPECT_EQ(r.examples.cols, 2 * 320);
  EXPECT_EQ(r.examples.rows, 4 * 240);
  ASSERT_EQ(r.worst_pages.size(), 2u);
  EXPECT_EQ(r.worst_pages[0].cols, 5 * 320);
  EXPECT_EQ(r.worst_pages[0].rows, 5 * 240);
  EXPECT_EQ(r.worst_pages[1].rows, 240);
  EXPECT_TRUE(r.segmenter.keep_maps);

  RecordingSource quiet;
  const InHandExperimentResult none = runInHandExperiment(smallRun(2), quiet, {true});
  EXPECT_TRUE(none.examples.empty());
  EXPECT_TRUE(none.worst_pages.empty());
  EXPECT_FALSE(none.segmenter.keep_maps);
}

TEST(InHandExperiment, JsonNamesItsFormatAndCarriesTheResult) {
  RecordingSource src;
  InHandExperimentOptions o = smallRun(2);
  o.extended = true;
  const InHandExperimentResult r = runInHandExperiment(o, src, {true});
  const Json j = r.toJson();
  EXPECT_EQ(j["format"], "mop-segmentation-experiment");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["experiment"], "segmentation");
  const Json& in = j["inhand"];
  EXPECT_EQ(in["views"], 6);
  EXPECT_DOUBLE_EQ(in["mean_iou"].get<double>(), r.all.mean_iou);
  EXPECT_EQ(in["stereo"], true);
  EXPECT_EQ(in["seed"], 11);
  EXPECT_EQ(in["segmenter"]["extended"], true);
  EXPECT_EQ(in["groups"].size(), 3u);
  EXPECT_FALSE(in.contains("views_detail"));  // only rendered sources list their views
  EXPECT_FALSE(in.contains("self_model"));

  RecordingSource rendered;
  rendered.info = RenderedSourceInfo{};
  rendered.info->views_replaced = 3;
  const Json k = runInHandExperiment(smallRun(2), rendered, {true}).toJson()["inhand"];
  ASSERT_EQ(k["views_detail"].size(), 6u);
  EXPECT_EQ(k["views_replaced_object_hidden"], 3);
  EXPECT_EQ(k["viewpoint_band_deg"], Json::parse(R"({"theta": [0, 90], "phi": [160, 270]})"));
  EXPECT_EQ(k["views_detail"][5]["group"], "synthetic-fk-error-2.5cm");

  // fromJson reads both documents back to the same documents, without the images.
  const InHandExperimentResult back = InHandExperimentResult::fromJson(j, "seg.json");
  EXPECT_EQ(back.toJson(), j);
  EXPECT_EQ(back.groups.size(), 3u);
  EXPECT_DOUBLE_EQ(back.all.mean_iou, r.all.mean_iou);
  EXPECT_EQ(back.extended, true);
  EXPECT_FALSE(back.rendered.has_value());
  const Json kd = runInHandExperiment(smallRun(2), rendered, {true}).toJson();
  const InHandExperimentResult kb = InHandExperimentResult::fromJson(kd, "seg.json");
  EXPECT_EQ(kb.toJson(), kd);
  ASSERT_TRUE(kb.rendered.has_value());
  EXPECT_EQ(kb.rendered->views_replaced, 3);
  EXPECT_EQ(kb.views.size(), 6u);
  // An older file (no format), another version and a broken field are errors naming the file.
  for (const auto& [field, value] :
       std::vector<std::pair<std::string, Json>>{{"format", nullptr}, {"version", 2}}) {
    Json bad = j;
    if (value.is_null())
      bad.erase(field);
    else
      bad[field] = value;
    try {
      InHandExperimentResult::fromJson(bad, "seg.json");
      ADD_FAILURE() << field << " accepted";
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), "seg.json");
    }
  }
  Json bad = j;
  bad["inhand"]["segmenter"]["matcher"] = "laser";
  EXPECT_THROW(InHandExperimentResult::fromJson(bad, "seg.json"), IoError);
  bad = j;
  bad["inhand"]["groups"]["synthetic-hand"].erase("mean_iou");
  EXPECT_THROW(InHandExperimentResult::fromJson(bad, "seg.json"), IoError);
}

TEST(InHandExperiment, BadOptionsNameTheField) {
  RecordingSource src;
  InHandExperimentOptions o = smallRun();
  o.views = 0;
  try {
    runInHandExperiment(o, src);
    FAIL() << "views = 0 accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("views"), std::string::npos) << e.what();
  }
  o = smallRun();
  o.worst = 101;
  EXPECT_THROW(runInHandExperiment(o, src), InvalidArgument);
  o = smallRun();
  o.segmenter.inner_box_scale = 2;
  EXPECT_THROW(runInHandExperiment(o, src), InvalidArgument);
  EXPECT_TRUE(src.sampled.empty());  // nothing ran
  EXPECT_THROW(SyntheticInHandSource(-1), InvalidArgument);
}
