// Speed of the in-hand figure/ground segmentation (sec. 3.1.2) per 320×240 eye image, whole
// pipeline and per stage, on procedural in-hand scenes (mop::segment::makeSyntheticInHandScene).
// Peer: OpenCV's GrabCut (GMMs + graph cut too) initialised with the same outer rectangle.
//   build/bench/bench_segment --benchmark_format=json
// Times are per image; OpenCV is single-threaded (see main), so CPU time is the one-core cost.

#include <benchmark/benchmark.h>

#include <memory>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mop/active/sim_environment.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/segment/color_gmm.hpp"
#include "mop/segment/graph_cut.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "mop/segment/synthetic_scene.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/inhand_rig.hpp"

using namespace mop;
using namespace mop::segment;

namespace {

struct Scenes {
  std::vector<SyntheticInHandScene> s;
  Scenes() {
    for (int i = 0; i < 8; ++i) s.push_back(makeSyntheticInHandScene(500 + i));
  }
};

const Scenes& scenes() {
  static const Scenes sc;
  return sc;
}

ObjectBox boxOf(const SyntheticInHandScene& s) {
  ObjectBox b;
  b.T_object_in_camera = s.T_expected_in_camera;
  b.size = Eigen::Vector3d(0.19, 0.19, 0.19);
  return b;
}

// Mean IoU and stage times of the segmentations of a benchmark loop, as counters.
struct SegmentationStats {
  double iou = 0, lab = 0, train = 0, cut = 0, disp = 0, ll = 0;
  int n = 0;
  void add(const InHandSegmentation& r, const cv::Mat& truth) {
    iou += maskIoU(r.mask, truth);
    lab += r.timing.lab_ms;
    train += r.timing.train_ms;
    cut += r.timing.cut_ms;
    disp += r.timing.disparity_ms;
    ll += r.timing.likelihood_ms;
    ++n;
  }
  void report(benchmark::State& state, bool with_lab) const {
    state.counters["mean_iou"] = iou / n;
    if (with_lab) state.counters["lab_ms"] = lab / n;
    state.counters["train_ms"] = train / n;
    state.counters["likelihood_ms"] = ll / n;
    state.counters["disparity_ms"] = disp / n;
    state.counters["cut_ms"] = cut / n;
  }
};

void runSegmenter(benchmark::State& state, const InHandSegmenterOptions& o, bool stereo) {
  const InHandSegmenter seg(o);
  const auto& sc = scenes().s;
  std::size_t i = 0;
  SegmentationStats stats;
  for (auto _ : state) {
    const auto& s = sc[i++ % sc.size()];
    StereoInput st;
    if (stereo) st = StereoInput{s.right, {}, s.baseline};
    const InHandSegmentation r = seg.segment(s.left, s.camera, boxOf(s), st);
    benchmark::DoNotOptimize(r.mask.data);
    state.PauseTiming();
    stats.add(r, s.mask);
    state.ResumeTiming();
  }
  stats.report(state, false);
}

void BM_InHandSegment_Stereo(benchmark::State& state) { runSegmenter(state, {}, true); }
void BM_InHandSegment_Mono(benchmark::State& state) {
  InHandSegmenterOptions o;
  o.use_disparity = false;
  runSegmenter(state, o, false);
}
// The cut at full resolution instead of coarse-to-fine (half resolution + 2 px band).
void BM_InHandSegment_FullResCut(benchmark::State& state) {
  InHandSegmenterOptions o;
  o.cut_scale = 1.0;
  runSegmenter(state, o, true);
}
// The dissertation's configuration as far as it is stated: more training pixels, no
// post-processing, only the near-pixel disparity boost.
void BM_InHandSegment_ThesisLike(benchmark::State& state) {
  InHandSegmenterOptions o;
  o.max_training_samples = 2000;
  o.keep_largest_component = false;
  o.far_penalty = 0;
  o.exclude_far_from_object_model = false;
  runSegmenter(state, o, true);
}

// Rendered iCub rig views (mop::sim::InHandRig): 4 objects of each of the five presets, one
// viewpoint each from the dissertation's band, box from forward kinematics of the noisy
// (0.5°) encoder readings with the set's box edge, the self mask at those readings — the
// views of `mop experiment segmentation --source sim`, fewer of them. Empty without EGL.
struct RigView {
  cv::Mat left, right, truth, self;
  PinholeCamera camera;
  double baseline = 0;
  ObjectBox box;
};
struct RigViews {
  std::vector<RigView> v;
  std::string error;
  RigViews() try {
    sim::InHandRigOptions ro;
    ro.encoder_noise_deg = 0.5;
    sim::InHandRig rig(ro);
    const std::vector<sim::Viewpoint> targets = {
        sim::Viewpoint::fromDegrees(30, 190), sim::Viewpoint::fromDegrees(55, 220),
        sim::Viewpoint::fromDegrees(70, 250), sim::Viewpoint::fromDegrees(80, 175)};
    int k = 0;
    for (const std::string& preset : sim::inHandPresetNames()) {
      const sim::ObjectSet set = sim::loadInHandPreset(preset);
      const double edge = active::expectedBoxEdge(set);
      for (std::size_t i = 0; i < 4 && i < set.objects.size(); ++i, ++k) {
        rig.setObject(set.objects[i].model);
        sim::ViewpointTableOptions to;
        to.samples = 4000;
        to.seed = 7;
        const sim::ViewpointJointTable table(rig.geometry(), to);
        const sim::InHandView view = rig.render(table.solve(targets[i]).q, 100 + k);
        if (view.object_pixels < 200) continue;  // hidden object, as the experiment skips it
        const Eigen::VectorXd q = rig.geometry().arm().clampToLimits(view.q_reported);
        const sim::InHandState believed = rig.geometry().evaluate(q);
        RigView x;
        x.left = view.color;
        x.right = view.second_color;
        x.truth = view.mask;
        x.self = rig.selfMask(q);
        x.camera = view.state.main_camera;
        x.baseline = rig.geometry().options().baseline_m;
        x.box.T_object_in_camera =
            view.state.main_camera.T_camera_in_world().inverse() * believed.T_N_in_root;
        x.box.size = Eigen::Vector3d::Constant(edge);
        v.push_back(x);
      }
    }
  } catch (const mop::Error& e) {
    error = e.what();
  }
};
const RigViews& rigViews() {
  static const RigViews r;
  return r;
}

void runRig(benchmark::State& state, const InHandSegmenterOptions& o, bool self) {
  const RigViews& rv = rigViews();
  if (rv.v.empty()) {
    state.SkipWithError(("no rendered views: " + rv.error).c_str());
    return;
  }
  const InHandSegmenter seg(o);
  std::size_t i = 0;
  SegmentationStats stats;
  double px = 0;
  for (auto _ : state) {
    const RigView& x = rv.v[i++ % rv.v.size()];
    const InHandSegmentation r = seg.segment(
        x.left, x.camera, x.box, StereoInput{x.right, {}, x.baseline}, self ? x.self : cv::Mat());
    benchmark::DoNotOptimize(r.mask.data);
    state.PauseTiming();
    stats.add(r, x.truth);
    px += r.outer.area();
    state.ResumeTiming();
  }
  stats.report(state, true);
  state.counters["views"] = static_cast<double>(rv.v.size());
  state.counters["outer_px"] = px / stats.n;
}
// The dissertation's pipeline (mop's defaults) on rendered views.
void BM_Rig_Default(benchmark::State& state) { runRig(state, {}, false); }
// + self mask, inner box 0.35 (the configuration of the earlier rig results).
void BM_Rig_SelfModel(benchmark::State& state) {
  InHandSegmenterOptions o;
  o.inner_box_scale = 0.35;
  runRig(state, o, true);
}
// + the options beyond it (docs/segment.md, "rendered rig"): arg = re-estimation iterations.
void BM_Rig_Extended(benchmark::State& state) {
  InHandSegmenterOptions o = extendedOptions();
  o.reestimate_iterations = static_cast<int>(state.range(0));
  runRig(state, o, true);
}

// EM training alone, K components, full (0) or diagonal (1) covariance, on `samples` L*a*b*
// pixels, by mop's EM (trainer 0) or the peer cv::ml::EM (trainer 1) on the same samples and
// seed: args K, samples, diagonal, trainer.
void BM_GmmTrain(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto& s = scenes().s[0];
  const cv::Mat lab = bgrToLab(s.left).reshape(1, s.left.rows * s.left.cols);
  Rng rng(1);
  cv::Mat samples(n, 3, CV_32F);
  for (int i = 0; i < n; ++i)
    lab.row(static_cast<int>(rng.uniformInt(0, lab.rows - 1))).copyTo(samples.row(i));
  ColorGmmOptions o;
  o.components = k;
  if (state.range(2)) o.covariance = CovarianceShape::kDiagonal;
  if (state.range(3)) o.trainer = GmmTrainer::kOpenCv;
  for (auto _ : state) benchmark::DoNotOptimize(ColorGmm::train(samples, o, 3).components());
}

// Per-pixel Eq. (4) over a 160×160 crop, K = 5.
void BM_GmmLikelihood(benchmark::State& state) {
  const auto& s = scenes().s[0];
  const cv::Mat lab = bgrToLab(s.left);
  ColorGmmOptions o;
  o.components = 5;
  const cv::Mat samples = lab(cv::Rect(0, 0, 320, 40)).clone().reshape(1, 320 * 40);
  const ColorGmm g = ColorGmm::train(samples, o, 1);
  const cv::Mat crop = lab(cv::Rect(80, 40, 160, 160)).clone();
  for (auto _ : state) benchmark::DoNotOptimize(g.logLikelihood(crop).data);
}

// The 8-connected graph cut alone on an N×N crop with GMM-like unaries.
void BM_GraphCut(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto& s = scenes().s[0];
  InHandSegmenterOptions o;
  o.keep_maps = true;
  const auto r = InHandSegmenter(o).segment(s.left, s.camera, boxOf(s));
  cv::Mat ratio = r.object_log_likelihood - r.background_log_likelihood;
  cv::resize(ratio, ratio, cv::Size(n, n));
  cv::Mat co = cv::max(-ratio, 0.0), cb = cv::max(ratio, 0.0);
  cv::Mat lab = bgrToLab(s.left)(r.outer).clone();
  cv::resize(lab, lab, cv::Size(n, n));
  const PairwiseWeights w = contrastWeights(lab, 10.0, Connectivity::k8);
  for (auto _ : state) benchmark::DoNotOptimize(graphCut(co, cb, w).energy);
}

// Peer: cv::grabCut from the same outer rectangle (its own 5-component GMMs + graph cut),
// with `iterations` iterations.
void BM_Peer_OpenCvGrabCut(benchmark::State& state) {
  const int iters = static_cast<int>(state.range(0));
  const auto& sc = scenes().s;
  std::size_t i = 0;
  double iou = 0;
  int n = 0;
  for (auto _ : state) {
    const auto& s = sc[i++ % sc.size()];
    const BoxProjection p = projectBox(s.camera, boxOf(s).T_object_in_camera, boxOf(s).size);
    cv::Mat mask, bgd, fgd;
    cv::grabCut(s.left, mask, p.rect, bgd, fgd, iters, cv::GC_INIT_WITH_RECT);
    state.PauseTiming();
    const cv::Mat fg = (mask == cv::GC_FGD) | (mask == cv::GC_PR_FGD);
    iou += maskIoU(fg, s.mask);
    ++n;
    state.ResumeTiming();
  }
  state.counters["mean_iou"] = iou / n;
}

}  // namespace

BENCHMARK(BM_InHandSegment_Stereo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InHandSegment_Mono)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InHandSegment_FullResCut)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InHandSegment_ThesisLike)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rig_Default)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rig_SelfModel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rig_Extended)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GmmTrain)
    ->Args({3, 200, 0, 0})
    ->Args({3, 200, 0, 1})
    ->Args({5, 200, 0, 0})
    ->Args({5, 200, 0, 1})
    ->Args({3, 200, 1, 0})
    ->Args({3, 200, 1, 1})
    ->Args({5, 200, 1, 0})
    ->Args({5, 200, 1, 1})
    ->Args({5, 1000, 0, 0})
    ->Args({5, 1000, 0, 1})
    ->Args({5, 2000, 0, 0})
    ->Args({5, 2000, 0, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GmmLikelihood)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GraphCut)->Arg(80)->Arg(160)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Peer_OpenCvGrabCut)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond);
// OpenCV runs single-threaded here so that the reported CPU time (of the benchmark thread) is
// all the work one image costs on one core.
int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
