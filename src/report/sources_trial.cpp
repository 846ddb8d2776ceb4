// The output of `mop active recognize --viz DIR` (docs/active.md): trial.json (format
// mop-active-trial) and one view_NN.png per view (the eye's view, the planner's utility over the
// reachable view sphere, the object probabilities: the dissertation's Fig. 41).

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mop/active/viz.hpp"
#include "sources.hpp"

namespace mop::report::detail {

namespace {

// The per-view images of a trial (view_NN.png beside trial.json), stacked: eye view | utility
// over the reachable view sphere | bars; at most `max_images`, the others noted as skipped.
void addTrialViews(Folder& f, std::size_t steps, int max_images, Section& s) {
  std::vector<cv::Mat> views;
  std::vector<std::string> sources;
  std::size_t missing = 0;
  for (std::size_t i = 0; i < steps; ++i) {
    char png[32];
    std::snprintf(png, sizeof png, "view_%02zu.png", i);
    if (!f.has(png)) {
      ++missing;
      continue;
    }
    f.used.insert(png);
    if (static_cast<int>(views.size()) >= max_images) continue;
    // All views at the first one's width, each under a caption band.
    views.push_back(captioned(readImage(f.path(png)), "view " + std::to_string(i),
                              views.empty() ? 0 : views.front().cols, 20));
    sources.push_back(f.relPath(png));
  }
  if (missing > 0)
    s.skipped.push_back("per-view images: " + std::to_string(missing) + " of " +
                        std::to_string(steps) + " view_NN.png missing");
  if (static_cast<int>(sources.size()) + static_cast<int>(missing) < static_cast<int>(steps))
    s.skipped.push_back("per-view images: only the first " + std::to_string(max_images) + " shown");
  if (views.empty()) return;
  cv::Mat stack;
  cv::vconcat(views, stack);
  s.figures.push_back(imageFigure(
      "trial_views", "Eye view, planner utility on the view sphere, object probabilities",
      "Fig. 41",
      "Per view: the eye's image; the planner's expected utility over the reachable view "
      "sphere (θ down, φ across; white = current viewpoint, black = chosen next one); the "
      "object probabilities (green = the held object). Drawn by mop::active::writeTrialFigures.",
      sources, "mop active recognize --viz", stack));
}

}  // namespace

std::optional<Section> readTrial(Folder& f, int max_images) {
  const std::string name = "trial.json";
  if (!f.has(name)) return std::nullopt;
  const std::string where = f.path(name);
  const Json j = readJsonFile(where);
  if (!j.is_object()) return std::nullopt;
  if (!j.contains("format")) {
    if (j.contains("steps") && j.contains("recognizer"))
      throw IoError(where,
                    "no 'format' field: written by an older mop; rerun `mop active recognize "
                    "--viz DIR` to write it as format mop-active-trial, version 1");
    return std::nullopt;  // not ours
  }
  if (j.value("format", "") != "mop-active-trial") return std::nullopt;
  f.used.insert(name);
  const auto r = active::TrialRecord::fromJson(j, where);
  const std::string& held = r.object;
  Section s;
  s.experiment = "trial";
  s.dir = f.rel;
  s.title = "One recognition trial, step by step (sec. 3.5, Fig. 41): " + f.display();
  s.provenance.push_back(
      "written by `mop active recognize MEMORY --object NAME --viz DIR` "
      "(trial.json: format mop-active-trial)");
  s.provenance.push_back("held object: " + held + "; recognizer " + r.recognizer +
                         (r.planned ? ", planned views" : ", random views") +
                         (r.boosting ? ", boosting" : ""));

  Series entropy, p_true;
  entropy.label = "entropy H [nats]";
  entropy.color = "tab:blue";
  entropy.marker = "o";
  p_true.label = "P(" + held + ")";
  p_true.color = "tab:green";
  p_true.marker = "s";
  Table t;
  t.id = "trial_steps";
  t.title = "Viewpoints and beliefs per view";
  t.thesis = "Fig. 41";
  t.caption =
      "Each view's viewpoint on the sphere of the hand, the decision after it, the "
      "entropy of the object distribution and the probability of the held object.";
  t.sources = {f.relPath(name)};
  t.command = "mop active recognize --viz";
  t.header = {"view", "θ [deg]", "φ [deg]", "decision", "entropy [nats]", "P(held object)"};
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const active::TrialRecord::Step& st = r.steps[i];
    const double h = st.entropy, p = st.probabilities.at(held);
    entropy.x.push_back(static_cast<double>(i));
    entropy.y.push_back(h);
    p_true.x.push_back(static_cast<double>(i));
    p_true.y.push_back(p);
    t.rows.push_back({std::to_string(i), fixed(st.theta_deg, 1), fixed(st.phi_deg, 1), st.decision,
                      fixed(h, 3), fixed(p, 3)});
  }
  s.tables.push_back(t);

  Figure fb;
  fb.id = "trial_belief";
  fb.title = "Belief over the views of one trial";
  fb.thesis = "Fig. 41";
  fb.caption = "Entropy of the object distribution and probability of the held object (" + held +
               ") after each view; the decision after the last view is '" + r.decision + "'.";
  fb.sources = {f.relPath(name)};
  fb.command = "mop active recognize --viz";
  fb.spec = figureSpec(
      {linesPanel("entropy", "view", "entropy [nats]", {entropy}),
       linesPanel("held object", "view", "probability", {p_true}, std::make_pair(0.0, 1.02))},
      1, 2, 9.0, 3.6, "Fig. 41 counterpart: belief per view");
  s.figures.push_back(fb);

  addTrialViews(f, r.steps.size(), max_images, s);
  return s;
}

}  // namespace mop::report::detail
