// The outputs of `mop experiment active|rotation|vtm|segmentation` (docs/active.md,
// docs/segment.md), `mop eval-seg --json` and `mop scene --out` (docs/scene.md).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mop/active/world.hpp"
#include "mop/classify/scene_labels.hpp"
#include "mop/scene/evaluate_segmentation.hpp"
#include "mop/segment/inhand_experiment.hpp"
#include "sources.hpp"

namespace mop::report::detail {

namespace fs = std::filesystem;

namespace {

std::string worldText(const Json& j) {
  std::string s = "world: " + jsonScalar(j.value("world", Json("?")));
  if (j.contains("sim") && j["sim"].is_object())
    s += ", set " + jsonScalar(j["sim"].value("set", Json("?")));
  if (j.contains("objects")) s += ", " + jsonScalar(j["objects"]) + " objects";
  return s;
}

std::vector<double> iota(std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i);
  return x;
}

}  // namespace

namespace {

using active::ActiveExperimentResult;
using active::ConditionResult;

// Fig. 43/44 (or 47): accuracy, entropy and log loss per iteration and condition.
void addActiveCurves(Section& s, const Folder& f, const std::string& name,
                     const ActiveExperimentResult& r, bool sim_boxes) {
  std::vector<Series> acc, ent, ll;
  for (const ConditionResult& c : r.conditions) {
    Series a = conditionStyle(c.name);
    a.label = c.name;
    a.x = iota(c.accuracy.size());
    a.y = c.accuracy;
    acc.push_back(a);
    Series e = a;
    e.y = c.mean_entropy;
    ent.push_back(e);
    Series l = a;
    l.y = c.log_loss;
    ll.push_back(l);
  }
  Figure fa;
  fa.id = "active_accuracy";
  fa.title = "Iteration accuracy";
  fa.thesis = sim_boxes ? "Fig. 43" : "Fig. 47";
  fa.caption =
      "Fraction of trials whose decision is the held object after each view (iteration 0 = "
      "the first view), per condition: particle filter (pf) or kNN on keyframes, planned or "
      "random views, squares = boosting. " +
      worldText(r.world) + ".";
  fa.sources = {f.relPath(name)};
  fa.command = "mop experiment active";
  Json pa = linesPanel("", "iteration", "accuracy", acc, std::make_pair(0.0, 1.02), "lower right");
  pa["legend_columns"] = 2;
  fa.spec = figureSpec({pa}, 1, 1, 6.8, 4.8, fa.thesis + " counterpart: iteration accuracy");
  s.figures.push_back(fa);
  // A curve per condition, falling with the views (entropy, log loss): legend upper right.
  auto falling = [&](const std::string& id, const std::string& title, const std::string& thesis,
                     const std::string& caption, const std::string& ylabel,
                     const std::vector<Series>& series) {
    Figure fg = fa;
    fg.id = id;
    fg.title = title;
    fg.thesis = thesis;
    fg.caption = caption + " " + worldText(r.world) + ".";
    Json p = linesPanel("", "iteration", ylabel, series, std::nullopt, "upper right");
    p["legend_columns"] = 2;
    fg.spec = figureSpec({p}, 1, 1, 6.8, 4.8, title);
    s.figures.push_back(fg);
  };
  falling("active_entropy", "Iteration entropy", sim_boxes ? "Fig. 44" : "",
          "Mean entropy of the object distribution after each view [nats] (H = −Σ p log p), "
          "per condition.",
          "entropy [nats]", ent);
  falling("active_log_loss", "Iteration log loss", "",
          "Mean log loss of the held object after each view, −ln max(P(held object), 10⁻⁴) "
          "[nats], per condition: low only when the recogniser is right and sure "
          "(docs/active.md).",
          "log loss [nats]", ll);
}

// The values of the curves at selected iterations.
void addActiveTable(Section& s, const Folder& f, const std::string& name,
                    const ActiveExperimentResult& r, bool sim_boxes) {
  const std::size_t n_iter = r.conditions.front().accuracy.size();
  Table t;
  t.id = "active_table";
  t.title = "Accuracy after the first view and after k actions, entropy at the end";
  t.thesis = sim_boxes ? "Fig. 43, 44" : "Fig. 47";
  t.caption = "Values of Fig. 43/44 at selected iterations.";
  t.sources = {f.relPath(name)};
  t.command = "mop experiment active";
  std::vector<std::size_t> its;
  for (std::size_t k : {0, 1, 2, 3, 5, 10, 15, 20, 30, 50})
    if (k < n_iter) its.push_back(k);
  if (its.empty() || its.back() != n_iter - 1) its.push_back(n_iter - 1);
  t.header = {"condition", "trials"};
  for (auto k : its) t.header.push_back("acc. @" + std::to_string(k));
  t.header.push_back("entropy @" + std::to_string(n_iter - 1) + " [nats]");
  t.header.push_back("log loss @" + std::to_string(n_iter - 1) + " [nats]");
  for (const ConditionResult& c : r.conditions) {
    std::vector<std::string> row = {c.name, std::to_string(c.trials)};
    for (auto k : its) row.push_back(fixed(c.accuracy[k], 2));
    row.push_back(fixed(c.mean_entropy.back(), 3));
    row.push_back(fixed(c.log_loss.back(), 3));
    t.rows.push_back(row);
  }
  s.tables.push_back(t);
}

// Fig. 48: the accuracy after the last view per object and condition (without boosting), from
// the conditions' confusion matrices.
void addActivePerObject(Section& s, const Folder& f, const std::string& name,
                        const ActiveExperimentResult& r) {
  const std::size_t K = r.names.size(), n_iter = r.conditions.front().accuracy.size();
  std::vector<std::pair<std::string, std::vector<double>>> per_object_acc;
  for (const ConditionResult& c : r.conditions)
    if (c.name.find("boost") == std::string::npos)
      per_object_acc.push_back({c.name, perClassRecall(countRows(c.confusion.cast<double>()))});
  if (per_object_acc.empty()) return;
  Figure fo;
  fo.id = "active_accuracy_per_object";
  fo.title = "Accuracy per object after the last view";
  fo.thesis = "Fig. 48";
  fo.caption =
      "Fraction of each object's trials decided correctly after the last view (from the "
      "conditions' confusion matrices), conditions without boosting; the dissertation's "
      "Fig. 48 shows this for one object (the unmarked cup).";
  fo.sources = {f.relPath(name)};
  fo.command = "mop experiment active";
  fo.spec = figureSpec(
      {barsPanel("", "accuracy", r.names, per_object_acc, {}, std::make_pair(0.0, 1.05))}, 1, 1,
      std::max(6.5, 0.5 * static_cast<double>(K * per_object_acc.size()) / 2 + 3), 4.4,
      "Accuracy per object after " + std::to_string(n_iter - 1) + " iterations");
  fo.spec["panels"][0]["legend_columns"] = 2;
  s.figures.push_back(fo);
}

// One scatter panel per object (the first 12): the viewpoints of its trials (trials are stored
// object by object, `T` each).
std::vector<Json> activeViewpointPanels(Section& s, const ConditionResult& c,
                                        const std::vector<std::string>& objects, std::size_t T) {
  const std::size_t K = objects.size();
  std::vector<Json> panels;
  for (std::size_t o = 0; o < std::min<std::size_t>(K, 12); ++o) {
    Json xs = Json::array(), ys = Json::array(), ss = Json::array(), cs = Json::array();
    for (std::size_t t2 = o * T; t2 < (o + 1) * T; ++t2)
      for (std::size_t k = 0; k < c.viewpoints[t2].size(); ++k) {
        const active::Viewpoint& vp = c.viewpoints[t2][k];
        xs.push_back(active::rad2deg(vp.phi));
        ys.push_back(active::rad2deg(vp.theta));
        ss.push_back(6.0 + 6.0 * static_cast<double>(k));
        cs.push_back(static_cast<double>(k));
      }
    panels.push_back({{"type", "scatter"},
                      {"title", objects[o]},
                      {"xlabel", "azimuth φ [deg]"},
                      {"ylabel", "elevation θ [deg]"},
                      {"x", xs},
                      {"y", ys},
                      {"sizes", ss},
                      {"colors", cs},
                      {"xlim", {150, 280}},
                      {"ylim", {-5, 95}}});
  }
  if (K > 12)
    s.skipped.push_back("Fig. 49: viewpoints shown for the first 12 of " + std::to_string(K) +
                        " objects");
  return panels;
}

// Fig. 49: the viewpoints visited during the planned particle-filter trials of each object
// (dot size = iteration).
void addActiveViewpoints(Section& s, const Folder& f, const std::string& name,
                         const ActiveExperimentResult& r) {
  const auto T = static_cast<std::size_t>(r.trials_per_object);
  std::vector<Json> panels;
  for (const ConditionResult& c : r.conditions) {
    if (c.name != "pf+planned") continue;
    for (auto& p : activeViewpointPanels(s, c, r.names, T)) panels.push_back(std::move(p));
  }
  if (panels.empty()) {
    s.skipped.push_back(
        "Fig. 49 (viewpoints of the trials): no pf+planned condition in active.json");
    return;
  }
  const int cols = std::min<int>(4, static_cast<int>(panels.size()));
  const int prow = (static_cast<int>(panels.size()) + cols - 1) / cols;
  Figure fv;
  fv.id = "active_viewpoints";
  fv.title = "Viewpoints visited during the planned recognition trials";
  fv.thesis = "Fig. 49";
  fv.caption = "Viewpoints (azimuth φ, elevation θ) of every pf+planned trial per held object (" +
               std::to_string(T) +
               " trials each); dot size and colour grow with the iteration (first "
               "views smallest, dark).";
  fv.sources = {f.relPath(name)};
  fv.command = "mop experiment active";
  fv.spec = figureSpec(panels, prow, cols, 3.6 * cols, 3.1 * prow, fv.title);
  s.figures.push_back(fv);
}

}  // namespace

std::optional<Section> readActive(Folder& f) {
  const std::string name = "active.json";
  if (!f.has(name)) return std::nullopt;
  const auto r = ActiveExperimentResult::fromJson(f.json(name), f.path(name));
  Section s;
  s.experiment = "active";
  s.dir = f.rel;
  s.title = "Active in-hand recognition (chapter 3, sec. 3.6.1): " + f.display();
  s.provenance.push_back("written by `mop experiment active` (active.json: experiment = active)");
  s.provenance.push_back(worldText(r.world));
  s.provenance.push_back("keyframes: " + std::to_string(r.keyframes));
  s.provenance.push_back("trials_per_object: " + std::to_string(r.trials_per_object));
  s.provenance.push_back("iterations: " + std::to_string(r.iterations));
  for (const char* csv : {"active_accuracy.csv", "active_entropy.csv"})
    if (f.has(csv)) f.used.insert(csv);
  // The box world and the rendered boxes24 set are the simulation of sec. 3.6.1 (Fig. 43/44);
  // the other rendered sets stand in for the real iCub sets of sec. 3.6.2 (Fig. 47).
  const Json& w = r.world;
  const bool sim_boxes =
      w.value("world", "") != "sim" ||
      (w.contains("sim") && w["sim"].is_object() && w["sim"].value("set", "") == "boxes24");
  addActiveCurves(s, f, name, r, sim_boxes);
  addActiveTable(s, f, name, r, sim_boxes);
  addActivePerObject(s, f, name, r);   // Fig. 48
  addActiveViewpoints(s, f, name, r);  // Fig. 49
  return s;
}

std::optional<Section> readRotation(Folder& f) {
  const std::string name = "rotation.json";
  if (!f.has(name)) return std::nullopt;
  const auto r = active::RotationExperimentResult::fromJson(f.json(name), f.path(name));
  const std::vector<double>& offsets = r.offsets_deg;
  Section s;
  s.experiment = "rotation";
  s.dir = f.rel;
  s.title = "Sensitivity to grasp changes (sec. 3.6.1.2): " + f.display();
  s.provenance.push_back(
      "written by `mop experiment rotation` (file name rotation.json; the file "
      "does not record the command)");
  s.provenance.push_back(worldText(r.world));
  if (f.has("rotation.csv")) f.used.insert("rotation.csv");
  std::vector<Series> series;
  Table t;
  t.id = "rotation_table";
  t.title = "Accuracy after the last iteration per grasp rotation";
  t.thesis = "Fig. 45";
  t.sources = {f.relPath(name)};
  t.command = "mop experiment rotation";
  t.header = {"condition"};
  for (double o : offsets) t.header.push_back(fixed(o, 0) + "°");
  for (const auto& [c, v] : r.accuracy) {
    Series sr = conditionStyle(c);
    sr.label = c;
    sr.x = offsets;
    sr.y = v;
    std::vector<std::string> row = {c};
    for (double a : v) row.push_back(fixed(a, 2));
    series.push_back(sr);
    t.rows.push_back(row);
  }
  Figure fig;
  fig.id = "rotation_accuracy";
  fig.title = "Accuracy after the last iteration for different amounts of object rotation";
  fig.thesis = "Fig. 45";
  fig.caption =
      "The object turned in the hand about the hand's z axis by the offset after learning; "
      "accuracy after the last view per condition. " +
      worldText(r.world) + ".";
  fig.sources = {f.relPath(name)};
  fig.command = "mop experiment rotation";
  Json p = linesPanel("", "grasp rotation [deg]", "accuracy", series, std::make_pair(0.0, 1.02),
                      "lower left");
  p["xticks"] = offsets;
  fig.spec = figureSpec({p}, 1, 1, 6.4, 4.6, "Fig. 45 counterpart: accuracy vs grasp rotation");
  s.figures.push_back(fig);
  s.tables.push_back(t);
  return s;
}

std::optional<Section> readVtm(Folder& f) {
  const std::string name = "vtm.json";
  if (!f.has(name)) return std::nullopt;
  const auto r = active::VtmExperimentResult::fromJson(f.json(name), f.path(name));
  const std::vector<std::string>& objects = r.names;
  const Json& j = r.world;
  Section s;
  s.experiment = "vtm";
  s.dir = f.rel;
  s.title = "View-Transition-Map recognition (sec. 3.2.5): " + f.display();
  s.provenance.push_back(
      "written by `mop experiment vtm` (file name vtm.json; the file does not "
      "record the command)");
  s.provenance.push_back(worldText(j));
  std::vector<double> xs, ys;
  Table t;
  t.id = "vtm_table";
  t.title = "VTM recognition accuracy per grasp rotation";
  t.thesis = "Fig. 34";
  t.sources = {f.relPath(name)};
  t.command = "mop experiment vtm";
  t.header = {"grasp rotation [deg]", "accuracy", "trials without decision"};
  std::vector<std::string> cols = objects;
  cols.push_back("(none)");
  for (const auto& o : r.offsets) {
    const double off = o.offset_deg, acc = o.accuracy;
    const auto conf = countRows(o.confusion.cast<double>());
    double none = 0;
    for (const auto& r : conf) none += r.back();
    xs.push_back(off);
    ys.push_back(acc);
    t.rows.push_back({fixed(off, 0), fixed(acc, 3), fixed(none, 0)});
    Figure fig;
    char id[64];
    std::snprintf(id, sizeof id, "vtm_confusion_%+.0f", off);
    fig.id = id;
    for (char& c : fig.id)
      if (c == '+')
        c = 'p';
      else if (c == '-')
        c = 'm';
    fig.thesis = std::abs(off) < 1e-9 ? "Fig. 32" : (std::abs(off - 30) < 1e-9 ? "Fig. 33" : "");
    fig.title = "Confusion matrix for VTM recognition, object rotated by " + fixed(off, 0) + "°";
    fig.caption =
        "Rows: the held object; columns: the decision after the trial ('(none)': no "
        "decision); rows normalised. Accuracy " +
        fixed(acc, 3) + ". " + worldText(j) + ".";
    fig.sources = {f.relPath(name)};
    fig.command = "mop experiment vtm";
    const bool annotate = objects.size() <= 30;
    Json p = confusionPanel("", conf, objects, cols, annotate, true);
    p["xlabel"] = "decision";
    p["ylabel"] = "held object";
    p["cmap"] = "Reds";
    const double side = std::max(4.5, 0.3 * static_cast<double>(objects.size()) + 2.5);
    fig.spec = figureSpec({p}, 1, 1, side + 1, side, fig.title);
    s.figures.push_back(fig);
  }
  s.tables.push_back(t);
  if (xs.size() >= 2) {
    Series sr;
    sr.label = "VTM";
    sr.x = xs;
    sr.y = ys;
    sr.marker = "o";
    Figure fig;
    fig.id = "vtm_accuracy_vs_rotation";
    fig.title = "VTM recognition performance for different amounts of object rotation";
    fig.thesis = "Fig. 34";
    fig.caption =
        "Accuracy of View-Transition-Map recognition with the object turned in the hand. " +
        worldText(j) + ".";
    fig.sources = {f.relPath(name)};
    fig.command = "mop experiment vtm";
    Json p = linesPanel("", "grasp rotation [deg]", "accuracy", {sr}, std::make_pair(0.0, 1.02),
                        "lower left");
    p["xticks"] = xs;
    fig.spec = figureSpec({p}, 1, 1, 6.0, 4.4, "Fig. 34 counterpart: VTM accuracy vs rotation");
    s.figures.push_back(fig);
  } else {
    s.skipped.push_back(
        "Fig. 34 (accuracy vs rotation): vtm.json has a single offset (run with --offsets)");
  }
  return s;
}

std::optional<Section> readSegmentation(Folder& f) {
  const std::string name = "segmentation_inhand.json";
  if (!f.has(name)) return std::nullopt;
  const auto r = segment::InHandExperimentResult::fromJson(f.json(name), f.path(name));
  Section s;
  s.experiment = "segmentation";
  s.dir = f.rel;
  s.title = "In-hand figure/ground segmentation (sec. 3.1.2): " + f.display();
  s.provenance.push_back(
      "written by `mop experiment segmentation` (segmentation_inhand.json: experiment = "
      "segmentation)");
  s.provenance.push_back("source: " + r.source);
  s.provenance.push_back(std::string("stereo: ") + (r.segmenter.use_disparity ? "true" : "false"));
  if (r.rendered)
    s.provenance.push_back(std::string("self_model: ") +
                           (r.rendered->self_model ? "true" : "false"));
  s.provenance.push_back("seed: " + std::to_string(r.seed));
  if (r.rendered) {
    s.provenance.push_back("encoder_noise_deg: " + jsonScalar(r.rendered->encoder_noise_deg));
    s.provenance.push_back("views_replaced_object_hidden: " +
                           std::to_string(r.rendered->views_replaced));
  }
  s.provenance.push_back("note: " + r.note);
  Table t;
  t.id = "segmentation_table";
  t.title = "Mask quality against the exact mask";
  t.caption =
      "IoU of the segmented mask with the true object mask per view group; mean_ms is the "
      "wall time per image in that run (the speed figure is bench_segment's).";
  t.sources = {f.relPath(name)};
  t.command = "mop experiment segmentation";
  t.header = {"group",   "views",       "failed",        "mean IoU", "median IoU",
              "min IoU", "views ≥ 0.9", "IoU w/o robot", "ms/image"};
  std::vector<std::string> cats;
  std::vector<double> mean, median;
  auto row = [&](const std::string& g, const segment::InHandSummary& v) {
    std::vector<std::string> cells = {g, std::to_string(v.views), std::to_string(v.failed)};
    if (v.views > 0) {
      cells.push_back(fixed(v.mean_iou, 3));
      cells.push_back(fixed(v.median_iou, 3));
      cells.push_back(fixed(v.min_iou, 3));
      cells.push_back(percent(v.fraction_iou_ge_0_9, 0) + " %");
      cells.push_back(fixed(v.mean_iou_ignoring_robot.value_or(std::nan("")), 3));
      cells.push_back(fixed(v.mean_ms, 1));
      cats.push_back(g);
      mean.push_back(v.mean_iou);
      median.push_back(v.median_iou);
    } else {
      for (int k = 0; k < 6; ++k) cells.push_back("–");
    }
    t.rows.push_back(cells);
  };
  for (const auto& [g, v] : r.groups) row(g, v);
  row("all", r.all);
  s.tables.push_back(t);
  if (!cats.empty()) {
    Figure fig;
    fig.id = "segmentation_iou";
    fig.title = "In-hand segmentation: mean and median IoU per group";
    fig.caption = "The dissertation reports no IoU (sec. 3.1.2 shows examples, Fig. 26).";
    fig.sources = {f.relPath(name)};
    fig.command = "mop experiment segmentation";
    fig.spec = figureSpec({barsPanel("", "IoU", cats, {{"mean IoU", mean}, {"median IoU", median}},
                                     {}, std::make_pair(0.0, 1.0))},
                          1, 1, std::max(5.0, 1.1 * static_cast<double>(cats.size()) + 2), 4.2,
                          "Segmentation quality (IoU)");
    s.figures.push_back(fig);
  }
  const std::string png = "segmentation_inhand_examples.png";
  if (f.has(png)) {
    f.used.insert(png);
    const cv::Mat img = readImage(f.path(png));
    Figure fig;
    fig.id = "segmentation_examples";
    fig.title = "Segmentation examples";
    fig.thesis = "Fig. 26";
    fig.caption =
        "Rows: example views (left: eye image with the expected-object boxes and the mask "
        "contour; right: the pixels kept), as written by the experiment.";
    fig.sources = {f.relPath(png)};
    fig.command = "mop experiment segmentation";
    fig.image = img;
    s.figures.push_back(fig);
  } else {
    s.skipped.push_back("Fig. 26 (segmentation examples): " + png + " not in " + f.display());
  }
  return s;
}

std::optional<Section> readEvalSeg(Folder& f, const std::string& name, const Json& doc) {
  // Ours by its format; a document of the eval-seg shape without it (an older mop, or another
  // format) is refused by the reader, naming the file.
  const bool ours = doc.is_object() &&
                    doc.value("format", "") == std::string(scene::kSegmentationEvaluationFormat);
  const bool shape = doc.is_object() && doc.contains("clouds") && doc.contains("summary") &&
                     doc.contains("options");
  if (!ours && !shape) return std::nullopt;
  const std::string where = f.path(name);
  const scene::SegmentationEvaluation e = scene::SegmentationEvaluation::fromJson(doc, where);
  Section s;
  s.experiment = "eval-seg";
  s.dir = f.rel;
  s.title = "Table-top segmentation on labelled clouds (sec. 2.6.4): " + f.relPath(name);
  s.provenance.push_back("written by `mop eval-seg DIR --json > " + name + "` (format " +
                         scene::kSegmentationEvaluationFormat +
                         "; the command line is not recorded)");
  s.provenance.push_back("clouds: " + std::to_string(e.ours.clouds.size()));
  std::vector<std::pair<std::string, const scene::MethodEvaluation*>> methods = {
      {"mop mean shift", &e.ours}};
  for (const auto& [p, m] : e.peers) methods.push_back({p, &m});
  Table t;
  t.id = "evalseg_table_" + fs::path(name).stem().string();
  t.title = "Segmentation of the labelled clouds per subset";
  t.caption =
      "found: objects whose best candidate has IoU ≥ 0.5; recall = found / objects; precision: "
      "candidates matching an object; over/under: over- and under-segmented objects; ms: wall "
      "time per cloud in that run (docs/scene.md).";
  t.sources = {f.relPath(name)};
  t.command = "mop eval-seg";
  t.header = {"subset",    "method", "clouds", "objects",  "found",   "recall",
              "precision", "over",   "under",  "mean IoU", "ms/cloud"};
  std::vector<std::string> order = {"boxes", "stacked", "occluded", "cylindrical", "other", "all"};
  std::set<std::string> subsets;
  for (const auto& m : methods)
    for (const auto& [k, v] : m.second->summary) subsets.insert(k);
  for (const auto& k : subsets)
    if (std::find(order.begin(), order.end(), k) == order.end()) order.insert(order.end() - 1, k);
  std::vector<std::string> cats;
  std::vector<std::pair<std::string, std::vector<double>>> groups;
  for (const auto& m : methods) groups.push_back({m.first, {}});
  for (const auto& sub : order) {
    if (!subsets.count(sub)) continue;
    cats.push_back(sub);
    for (std::size_t mi = 0; mi < methods.size(); ++mi) {
      const auto& sm = methods[mi].second->summary;
      const auto it = sm.find(sub);
      if (it == sm.end()) {
        groups[mi].second.push_back(std::nan(""));
        continue;
      }
      const scene::SegmentationScore& v = it->second;
      t.rows.push_back({sub, methods[mi].first, fixed(v.clouds, 0), fixed(v.objects, 0),
                        fixed(v.found, 0), fixed(v.recall(), 3), fixed(v.precision(), 3),
                        fixed(v.over_segmented, 0), fixed(v.under_segmented, 0),
                        fixed(v.meanIou(), 3), fixed(v.msPerCloud(), 0)});
      groups[mi].second.push_back(v.meanIou());
    }
  }
  if (cats.empty()) throw IoError(where, "field 'summary': no subsets");
  s.tables.push_back(t);
  Figure fig;
  fig.id = "evalseg_iou_" + fs::path(name).stem().string();
  fig.title = "Table-top segmentation: mean IoU per subset and method";
  fig.caption =
      "Mean over objects of the best candidate IoU; mop's mean-shift pipeline (sec. 2.6.4) "
      "and the PCL peers of the same run. The dissertation gives no numbers for this step.";
  fig.sources = {f.relPath(name)};
  fig.command = "mop eval-seg";
  fig.spec = figureSpec({barsPanel("", "mean IoU", cats, groups, {}, std::make_pair(0.0, 1.0))}, 1,
                        1, std::max(5.5, 1.2 * static_cast<double>(cats.size()) + 2), 4.2,
                        "Segmentation of labelled clouds");
  s.figures.push_back(fig);
  return s;
}

std::optional<Section> readScenes(Folder& f, int max_images) {
  std::vector<std::string> stems;
  std::map<std::string, classify::SceneDocument> docs;
  for (const auto& n : f.files) {
    const std::string suffix = "_scene.json";
    if (n.size() > suffix.size() &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) {
      const std::string stem = n.substr(0, n.size() - suffix.size());
      const Json j = readJsonFile(f.path(n));
      if (!j.is_object() || j.value("format", "") != std::string(classify::kSceneDocumentFormat))
        continue;  // not ours
      docs.emplace(stem, classify::SceneDocument::fromJson(j, f.path(n)));
      f.used.insert(n);
      stems.push_back(stem);
    }
  }
  if (stems.empty()) return std::nullopt;
  // Natural order (learn3 before learn30).
  auto key = [](const std::string& a) {
    const auto p = a.find_first_of("0123456789");
    long n = -1;
    if (p != std::string::npos) n = std::strtol(a.c_str() + p, nullptr, 10);
    return std::make_pair(a.substr(0, p), n);
  };
  std::sort(stems.begin(), stems.end(), [&](const std::string& a, const std::string& b) {
    return key(a) != key(b) ? key(a) < key(b) : a < b;
  });
  Section s;
  s.experiment = "scene";
  s.dir = f.rel;
  s.title = "Table-top scenes (sec. 2.6.4): " + f.display();
  s.provenance.push_back("written by `mop scene CLOUD --out DIR` (format mop-scene-candidates)");
  Table t;
  t.id = "scene_candidates" +
         std::string(f.rel == "." ? "" : "_" + fs::path(f.rel).filename().string());
  t.title = "Object candidates per scene";
  t.caption =
      "Candidates of the table-top pipeline (sec. 2.6.4) per cloud: points of each candidate "
      "and, with --model, its class and calibrated probability.";
  t.command = "mop scene";
  t.header = {"scene", "plane", "candidates", "points", "labels (p)", "ms"};
  for (const auto& stem : stems) {
    const classify::SceneDocument& d = docs.at(stem);
    t.sources.push_back(f.relPath(stem + "_scene.json"));
    std::string points, labels;
    for (const auto& c : d.candidates) {
      points += (points.empty() ? "" : ", ") + std::to_string(c.points);
      if (c.label)
        labels += (labels.empty() ? "" : ", ") + *c.label + " (" +
                  fixed(c.probabilities.at(*c.label), 2) + ")";
    }
    t.rows.push_back({stem, d.plane_found ? "found" : "none", std::to_string(d.candidates.size()),
                      points.empty() ? "–" : points, labels.empty() ? "–" : labels,
                      fixed(d.ms + d.classify_ms, 0)});
  }
  s.tables.push_back(t);
  std::vector<cv::Mat> tiles;
  std::vector<std::string> sources, without_image;
  const int tile_w = 480;
  for (const auto& stem : stems) {
    const std::string png = stem + "_scene.png";
    if (!f.has(png)) {
      without_image.push_back(stem);
      continue;
    }
    f.used.insert(png);
    if (static_cast<int>(tiles.size()) >= max_images) continue;
    tiles.push_back(captioned(readImage(f.path(png)), stem, tile_w));
    sources.push_back(f.relPath(png));
  }
  if (!without_image.empty())
    s.skipped.push_back("scene images of " + jsonScalar(Json(without_image)) +
                        ": no <stem>_scene.png (unorganized clouds give no image)");
  if (static_cast<int>(sources.size()) < static_cast<int>(stems.size() - without_image.size()))
    s.skipped.push_back("scene mosaic: only the first " + std::to_string(max_images) + " of " +
                        std::to_string(stems.size() - without_image.size()) + " images shown");
  if (!tiles.empty()) {
    // Mosaic: 3 tiles per row, rows padded to the tallest tile.
    const int per_row = std::min<int>(3, static_cast<int>(tiles.size()));
    std::vector<cv::Mat> rows;
    for (std::size_t i = 0; i < tiles.size(); i += static_cast<std::size_t>(per_row)) {
      int h = 0;
      for (std::size_t k = i; k < std::min(tiles.size(), i + per_row); ++k)
        h = std::max(h, tiles[k].rows);
      cv::Mat row(h, tile_w * per_row, CV_8UC3, cv::Scalar(255, 255, 255));
      for (std::size_t k = i; k < std::min(tiles.size(), i + per_row); ++k)
        tiles[k].copyTo(row(cv::Rect(static_cast<int>(k - i) * tile_w, 0, tile_w, tiles[k].rows)));
      rows.push_back(row);
    }
    cv::Mat mosaic;
    cv::vconcat(rows, mosaic);
    s.figures.push_back(imageFigure(
        "scene_mosaic" + std::string(f.rel == "." ? "" : "_" + fs::path(f.rel).filename().string()),
        "Object candidates in table-top scenes", "Fig. 23",
        "The annotated images of `mop scene` (boxes, and with --model the class and its "
        "confidence in [−1, 1]), tiled with OpenCV.",
        sources, "mop scene", mosaic));
  }
  return s;
}

cv::Mat readImage(const std::string& path) {
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw IoError(path, "not a readable PNG image");
  return img;
}

cv::Mat captioned(const cv::Mat& image, const std::string& caption, int width, int band) {
  cv::Mat tile = image;
  if (width > 0 && image.cols != width)
    cv::resize(image, tile, cv::Size(width, std::max(1, image.rows * width / image.cols)), 0, 0,
               cv::INTER_AREA);
  cv::Mat framed(tile.rows + band, tile.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  tile.copyTo(framed(cv::Rect(0, band, tile.cols, tile.rows)));
  cv::putText(framed, caption, cv::Point(4, band - 6), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return framed;
}

Figure imageFigure(std::string id, std::string title, std::string thesis, std::string caption,
                   std::vector<std::string> sources, std::string command, cv::Mat image) {
  Figure fig;
  fig.id = std::move(id);
  fig.title = std::move(title);
  fig.thesis = std::move(thesis);
  fig.caption = std::move(caption);
  fig.sources = std::move(sources);
  fig.command = std::move(command);
  fig.image = std::move(image);
  return fig;
}

}  // namespace mop::report::detail
