// active::RigInHandSource: the rendered rig's views for the in-hand segmentation experiment,
// checked against the rig's own geometry (the held object lies in its expected box), the set's
// object order and sizes, and the source's options.

#include "mop/active/segmentation_source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "mop/active/sim_environment.hpp"
#include "mop/core/error.hpp"
#include "mop/core/json.hpp"
#include "mop/sim/inhand_presets.hpp"

using namespace mop;
using namespace mop::active;

namespace {
RigInHandSourceOptions quick() {
  RigInHandSourceOptions o;
  o.sets = {"cups-dots"};
  o.table_samples = 3000;
  return o;
}
}  // namespace

// Without encoder noise the box comes from the true joints, so the object's pixels lie inside
// the projection of its box; view v holds object v mod N of the set.
TEST(RigInHandSource, ViewsShowTheHeldObjectInsideItsBox) {
  RigInHandSourceOptions o = quick();
  o.encoder_noise_deg = 0;
  RigInHandSource src(o);
  ASSERT_EQ(src.groups(), std::vector<std::string>{"cups-dots"});
  const sim::ObjectSet set = sim::loadInHandPreset("cups-dots");
  src.beginGroup(0, 3, 2);
  for (int v = 0; v < 2; ++v) {
    const segment::InHandSample x = src.sample(v);
    EXPECT_EQ(x.group, "sim-cups-dots");
    EXPECT_EQ(x.object, set.objects[std::size_t(v) % set.objects.size()].name);
    EXPECT_DOUBLE_EQ(x.box.size.x(), expectedBoxEdge(set));
    const int truth = cv::countNonZero(x.truth);
    EXPECT_GE(truth, 200);  // hidden views are replaced
    const segment::BoxProjection p =
        segment::projectBox(x.camera, x.box.T_object_in_camera, x.box.size);
    ASSERT_TRUE(p.in_front);
    const int inside = cv::countNonZero(x.truth(p.rect));  // rect is clipped to the image
    EXPECT_GE(inside, 0.99 * truth) << "view " << v;
    EXPECT_FALSE(x.right.empty());  // stereo by default
    EXPECT_TRUE(x.self_mask.empty());
    EXPECT_EQ(x.robot_truth.size(), x.truth.size());
    EXPECT_GT(x.baseline, 0.0);
    EXPECT_GE(x.viewpoint[0], -1.0);
    EXPECT_LE(x.viewpoint[0], 91.0);
  }
  const auto info = src.rendered();
  ASSERT_TRUE(info);
  EXPECT_EQ(info->encoder_noise_deg, 0.0);
  EXPECT_FALSE(info->self_model);
}

TEST(RigInHandSource, SameSeedSameViewsAndOptionsReachTheSamples) {
  RigInHandSourceOptions o = quick();
  o.stereo = false;
  o.self_model = true;
  o.box_size_m = 0.3;
  RigInHandSource a(o), b(o);
  a.beginGroup(0, 9, 1);
  b.beginGroup(0, 9, 1);
  const segment::InHandSample xa = a.sample(0), xb = b.sample(0);
  EXPECT_EQ(cv::countNonZero(xa.truth != xb.truth), 0);
  EXPECT_EQ(xa.viewpoint, xb.viewpoint);
  EXPECT_TRUE(xa.right.empty());
  EXPECT_FALSE(xa.self_mask.empty());
  EXPECT_DOUBLE_EQ(xa.box.size.x(), 0.3);
  EXPECT_TRUE(a.rendered()->self_model);
}

TEST(RigInHandSource, EveryPresetByDefaultAndBadOptionsBeforeRendering) {
  RigInHandSourceOptions o = quick();
  o.sets = {"nosuchset"};
  try {
    RigInHandSource s(o);
    FAIL() << "unknown preset accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchset"), std::string::npos) << e.what();
  }
  o = quick();
  o.encoder_noise_deg = 11;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = quick();
  o.table_samples = 10;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = quick();
  o.box_size_m = 2;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.sets.clear();
  o.box_size_m = 0;
  EXPECT_EQ(RigInHandSource(o).groups(), sim::inHandPresetNames());
}

// `mop experiment segmentation` as a call: a bad run is refused before the folder exists; a run
// writes the document it returns, at the --quick size.
TEST(SegmentationRun, RefusesBeforeWritingAndWritesWhatItReturns) {
  namespace fs = std::filesystem;
  const fs::path out =
      fs::temp_directory_path() / ("mop_segmentation_run_" + std::to_string(::getpid()));
  fs::remove_all(out);
  SegmentationRun run;
  run.out = out.string();
  run.rig.box_size_m = 3;
  EXPECT_THROW(runSegmentationRun(run), InvalidArgument);
  run.rig.box_size_m = 0;
  run.source = "kinect";
  EXPECT_THROW(runSegmentationRun(run), InvalidArgument);
  EXPECT_FALSE(fs::exists(out));

  run.source = "synthetic";
  run.quick = true;
  run.experiment.views = 40;
  ProgressOptions quiet;
  quiet.quiet = true;
  const segment::InHandExperimentResult r = runSegmentationRun(run, quiet);
  EXPECT_EQ(r.source, "synthetic");
  for (const auto& [group, summary] : r.groups) EXPECT_LE(summary.views, 12u) << group;
  std::ifstream in(out / "segmentation_inhand.json");
  EXPECT_EQ(Json::parse(in), r.toJson());
  EXPECT_TRUE(fs::exists(out / "segmentation_inhand_examples.png"));
  fs::remove_all(out);
}
