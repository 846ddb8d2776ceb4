// The output of `mop experiment categorization` (docs/categorization.md) → Table 3, Table 4,
// Fig. 16 (ROC), Fig. 17-18 (confusion matrices), Fig. 19-22 (learning curves), the real mOSD
// results of sec. 2.6.4.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "mop/classify/categorization_experiment.hpp"
#include "sources.hpp"

namespace mop::report::detail {

namespace {

using classify::CategorizationExperimentResult;
using classify::CategorizationSummary;
using classify::LearningCurve;
using classify::ProtocolConfusions;
using classify::RealMosdResult;
using MeanStdMap = std::map<std::string, learn::MeanStd>;

const char* kCommand = "mop experiment categorization";

// Descriptor names of mop::features and the dissertation's names and values (Table 3, MPI-IPA
// column; accuracies in %).
struct ThesisDescriptor {
  const char* name;
  const char* thesis_name;
  double thesis_single;
};
const std::vector<ThesisDescriptor> k2d = {{"surf", "SURF", 42.4},
                                           {"phog", "PHOG", 69.9},
                                           {"selfsim", "Self-Similarity", 41.7},
                                           {"color", "Color", 26.6}};
const std::vector<ThesisDescriptor> k3d = {{"d2", "Shape Distributions", 25.4},
                                           {"shape_index", "Shape Index", 34.6},
                                           {"sc3d", "Shape Context 3D", 55.2},
                                           {"depth_buffer", "Depth Buffer", 72.9}};
// Table 3 combined accuracies and the EERs of sec. 2.6.2 [%].
const std::map<std::string, std::pair<double, double>> kThesisModes = {
    {"2d", {66.6, 12.0}}, {"3d", {74.6, 8.7}}, {"2d+3d", {82.8, 6.2}}};
// Table 4 (2D only, 3D only, combined [%]) under mop's class names.
const std::map<std::string, std::vector<double>> kThesisTable4 = {
    {"binders", {81.9, 92.5, 94.2}},     {"books", {60.9, 90.4, 89.1}},
    {"bottles", {36.9, 73.9, 80.8}},     {"cans", {52.2, 84.7, 62.5}},
    {"coffee_pots", {72.8, 68.3, 80.6}}, {"cups", {76.0, 77.5, 94.6}},
    {"plates", {98.1, 93.9, 97.5}},      {"dish_liquids", {44.8, 47.4, 62.2}},
    {"mice", {88.9, 100.0, 98.3}},       {"pens", {54.2, 68.2, 75.3}},
    {"scissors", {80.0, 53.3, 70.0}},    {"screens", {78.9, 84.4, 92.2}},
    {"silverware", {75.6, 63.0, 80.8}},  {"drink_cartons", {12.2, 55.6, 81.9}}};

const std::vector<std::string> kModeOrder = {"2d", "3d", "2d+3d"};

std::string modeLabel(const std::string& m) {
  if (m == "2d") return "2D only";
  if (m == "3d") return "3D only";
  if (m == "2d+3d") return "2D+3D";
  return m;
}
std::string modeColor(const std::string& m) {
  if (m == "2d") return "tab:blue";
  if (m == "3d") return "tab:orange";
  if (m == "2d+3d") return "tab:green";
  return "";
}

// The names of a map in the thesis order first, then any others.
template <typename Map>
std::vector<std::string> orderedKeys(const Map& map, const std::vector<std::string>& first) {
  std::vector<std::string> out;
  for (const auto& k : first)
    if (map.count(k)) out.push_back(k);
  for (const auto& [k, v] : map)
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  return out;
}

struct Acc {
  double mean = std::nan(""), sd = std::nan(""), eer = std::nan("");
};
Acc accOf(const learn::MeanStd& m, double eer = std::nan("")) { return {m.mean, m.std, eer}; }
Acc modeAcc(const CategorizationSummary& res, const std::string& m) {
  const auto eer = res.mode_eer.find(m);
  return accOf(res.modes.at(m), eer == res.mode_eer.end() ? std::nan("") : eer->second);
}

Table table3(const CategorizationSummary& res, const std::string& source) {
  Table t;
  t.id = "categorization_table3";
  t.title = "Classification performance: normalised accuracy per descriptor and per mode";
  t.thesis = "Table 3";
  t.sources = {source};
  t.command = kCommand;
  t.caption =
      "Accuracy normalised by class size (mean per-class recall), mean ± std over the random "
      "object-wise splits, in %; EER of the pooled one-vs-rest ROC (Fig. 16). 'Thesis' columns: "
      "the dissertation's MPI-IPA values (Table 3; EERs from sec. 2.6.2).";
  t.header = {"modality", "descriptor",        "single [%]",          "combined [%]",
              "EER [%]",  "thesis single [%]", "thesis combined [%]", "thesis EER [%]"};
  const MeanStdMap& modes = res.modes;
  const MeanStdMap& descs = res.descriptors;
  std::set<std::string> listed;
  auto block = [&](const std::string& modality, const std::vector<ThesisDescriptor>& known,
                   const std::string& mode) {
    bool first = true;
    std::vector<std::vector<std::string>> rows;
    for (const auto& d : known) {
      if (!descs.count(d.name)) continue;
      listed.insert(d.name);
      const Acc a = accOf(descs.at(d.name));
      rows.push_back({first ? modality : "", d.name, percentPm(a.mean, a.sd), "", "",
                      fixed(d.thesis_single, 1), "", ""});
      first = false;
    }
    if (modes.count(mode)) {
      const Acc a = modeAcc(res, mode);
      const auto th = kThesisModes.at(mode);
      if (rows.empty()) rows.push_back({modality, "", "", "", "", "", "", ""});
      rows[0][3] = percentPm(a.mean, a.sd);
      rows[0][4] = percent(a.eer);
      rows[0][6] = fixed(th.first, 1);
      rows[0][7] = fixed(th.second, 1);
    }
    for (auto& r : rows) t.rows.push_back(r);
  };
  block("2D", k2d, "2d");
  block("3D", k3d, "3d");
  if (modes.count("2d+3d")) {
    const Acc a = modeAcc(res, "2d+3d");
    t.rows.push_back(
        {"2D+3D", "all", "", percentPm(a.mean, a.sd), percent(a.eer), "", "82.8", "6.2"});
  }
  for (const auto& [d, v] : descs) {
    if (listed.count(d)) continue;
    const Acc a = accOf(v);
    t.rows.push_back({"other", d, percentPm(a.mean, a.sd), "", "", "", "", ""});
  }
  for (const auto& [m, v] : modes) {
    if (kThesisModes.count(m)) continue;
    const Acc a = modeAcc(res, m);
    t.rows.push_back({"mode", m, "", percentPm(a.mean, a.sd), percent(a.eer), "", "", ""});
  }
  for (const auto& [p, v] : res.peers) {
    const Acc a = accOf(v);
    t.rows.push_back({"peer", p, percentPm(a.mean, a.sd), "", "", "", "", ""});
  }
  return t;
}

// Table 3 as bars, next to the dissertation's values.
Figure table3Bars(const CategorizationSummary& res, const std::string& source) {
  const MeanStdMap& descs = res.descriptors;
  std::vector<std::string> cats;
  std::vector<double> ours, ours_sd, thesis;
  auto add = [&](const std::string& label, const Acc& a, double th) {
    cats.push_back(label);
    ours.push_back(100 * a.mean);
    ours_sd.push_back(std::isnan(a.sd) ? 0.0 : 100 * a.sd);
    thesis.push_back(th);
  };
  for (const auto* known : {&k2d, &k3d})
    for (const auto& d : *known)
      if (descs.count(d.name)) add(d.name, accOf(descs.at(d.name)), d.thesis_single);
  for (const auto& [d, v] : descs) {
    const std::string& name = d;  // C++17 lambdas cannot capture structured bindings
    const bool known =
        std::any_of(k2d.begin(), k2d.end(), [&](const auto& x) { return name == x.name; }) ||
        std::any_of(k3d.begin(), k3d.end(), [&](const auto& x) { return name == x.name; });
    if (!known) add(d, accOf(v), std::nan(""));
  }
  for (const auto& m : orderedKeys(res.modes, kModeOrder)) {
    const auto th = kThesisModes.find(m);
    add("mode " + m, modeAcc(res, m), th == kThesisModes.end() ? std::nan("") : th->second.first);
  }
  for (const auto& [p, v] : res.peers) add(p, accOf(v), std::nan(""));
  Figure f;
  f.id = "categorization_table3_bars";
  f.title = "Normalised accuracy per descriptor, mode and peer";
  f.thesis = "Table 3";
  f.caption =
      "Table 3 as a chart: this run's mean ± std over splits (blue) beside the "
      "dissertation's MPI-IPA values (grey; none for the PCL peers and unknown names).";
  f.sources = {source};
  f.command = kCommand;
  f.spec = figureSpec({barsPanel("", "normalised accuracy [%]", cats,
                                 {{"this run", ours}, {"thesis (MPI-IPA)", thesis}}, {ours_sd, {}},
                                 std::make_pair(0.0, 100.0))},
                      1, 1, std::max(6.5, 0.55 * static_cast<double>(cats.size()) + 2), 4.8,
                      "Table 3: normalised accuracy");
  f.spec["panels"][0]["groups"][1]["color"] = "0.7";
  return f;
}

// The per-class values of `name` (none when the writer had none: every class without samples).
const MeanStdMap& perClassOf(const std::map<std::string, MeanStdMap>& pcs,
                             const std::string& name) {
  static const MeanStdMap kNone;
  const auto it = pcs.find(name);
  return it == pcs.end() ? kNone : it->second;
}

// Per-class accuracy: class → mean.
std::map<std::string, double> perClass(const MeanStdMap& pc) {
  std::map<std::string, double> out;
  for (const auto& [c, v] : pc) out[c] = v.mean;
  return out;
}

Table table4(const classify::ProtocolReport& rep, const std::vector<std::string>& classes,
             const std::string& source) {
  Table t;
  t.id = "categorization_table4";
  t.title = "Results by class";
  t.thesis = "Table 4";
  t.sources = {source};
  t.command = kCommand;
  t.caption =
      "Per-class accuracy [%], mean over splits. Of the three modes, the best is marked "
      "green, the second yellow, the worst red (as in the dissertation). 'Thesis' columns: "
      "Table 4 of the dissertation for the classes it has.";
  std::vector<std::string> ms;
  for (const auto& m : kModeOrder)
    if (rep.mode_accuracy.count(m)) ms.push_back(m);
  std::map<std::string, std::map<std::string, double>> mode_pc, desc_pc;
  for (const auto& m : ms) mode_pc[m] = perClass(perClassOf(rep.mode_per_class, m));
  for (const auto& [d, v] : rep.descriptor_accuracy)
    desc_pc[d] = perClass(perClassOf(rep.descriptor_per_class, d));
  t.header = {"class"};
  for (const auto& m : ms) t.header.push_back(modeLabel(m) + " [%]");
  t.header.push_back("best single descriptor [%]");
  for (const char* h : {"thesis 2D [%]", "thesis 3D [%]", "thesis combined [%]"})
    t.header.push_back(h);
  for (const auto& c : classes) {
    std::vector<std::string> row = {c}, mark = {""};
    std::vector<double> vals;
    for (const auto& m : ms) {
      const auto it = mode_pc[m].find(c);
      vals.push_back(it == mode_pc[m].end() ? std::nan("") : it->second);
      row.push_back(percent(vals.back()));
    }
    // Marks: rank the (finite) mode values of this row.
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < vals.size(); ++i)
      if (!std::isnan(vals[i])) idx.push_back(i);
    std::sort(idx.begin(), idx.end(),
              [&](std::size_t a, std::size_t b) { return vals[a] > vals[b]; });
    std::vector<std::string> marks(vals.size());
    if (idx.size() >= 2) {
      marks[idx.front()] = "best";
      marks[idx.back()] = "worst";
      if (idx.size() >= 3) marks[idx[1]] = "second";
    }
    for (const auto& m : marks) mark.push_back(m);
    std::string best;
    double best_v = -1;
    for (const auto& [d, pc] : desc_pc) {
      const auto it = pc.find(c);
      if (it != pc.end() && it->second > best_v) {
        best_v = it->second;
        best = d;
      }
    }
    row.push_back(best.empty() ? "–" : best + " " + percent(best_v));
    mark.push_back("");
    const auto th = kThesisTable4.find(c);
    for (int k = 0; k < 3; ++k) {
      row.push_back(th == kThesisTable4.end() ? "–"
                                              : fixed(th->second[static_cast<std::size_t>(k)], 1));
      mark.push_back("");
    }
    t.rows.push_back(row);
    t.marks.push_back(mark);
  }
  return t;
}

struct Confusion {
  std::vector<std::string> classes;
  std::vector<std::vector<double>> counts;
};
Confusion confusionOf(const learn::ConfusionMatrix& m, const std::vector<std::string>& classes) {
  return {classes, countRows(m.counts())};
}

Json confusionPanelOf(const std::string& title, const Confusion& c, bool annotate, bool colorbar) {
  char buf[96];
  std::snprintf(buf, sizeof buf, " (normalised accuracy %.1f %%)",
                100 * normalisedAccuracy(c.counts));
  Json p = confusionPanel(title + buf, c.counts, c.classes, c.classes, annotate, colorbar);
  p["xlabel"] = "predicted class";
  p["ylabel"] = "true class";
  return p;
}

double panelWidth(std::size_t classes) {
  return std::max(4.0, 0.33 * static_cast<double>(classes) + 2.2);
}

void confusionFigures(Section& s, Folder& f) {
  const std::string name = "confusion.json";
  if (!f.has(name)) {
    s.skipped.push_back("confusion matrices (Fig. 17, 18): confusion.json not in " + f.display());
    return;
  }
  const ProtocolConfusions j = ProtocolConfusions::fromJson(f.json(name), f.path(name));
  const std::vector<std::string>& classes = j.class_names;
  // Fig. 18: the modes, combined cues left, 3D middle, 2D right.
  {
    const auto& modes = j.modes;
    std::vector<Json> panels;
    std::size_t n = 0;
    for (const auto& m : {std::string("2d+3d"), std::string("3d"), std::string("2d")}) {
      if (!modes.count(m)) continue;
      const Confusion c = confusionOf(modes.at(m), classes);
      n = c.classes.size();
      panels.push_back(confusionPanelOf(modeLabel(m), c, true, false));
    }
    for (const auto& [m, v] : modes)
      if (m != "2d" && m != "3d" && m != "2d+3d")
        panels.push_back(confusionPanelOf(m, confusionOf(v, classes), true, false));
    if (!panels.empty()) {
      panels.back()["colorbar"] = "fraction of the true class";
      Figure fig;
      fig.id = "categorization_confusion_modes";
      fig.title = "Confusion matrices: combined cues, 3D only, 2D only";
      fig.thesis = "Fig. 18";
      fig.caption =
          "Composite classifier (MLP fusion) decisions on the test views, pooled over all "
          "splits; rows are the true class, each row normalised to 1; numbers are row "
          "percentages.";
      fig.sources = {f.relPath(name)};
      fig.command = kCommand;
      fig.spec =
          figureSpec(panels, 1, static_cast<int>(panels.size()),
                     panelWidth(n) * static_cast<double>(panels.size()) + 1, panelWidth(n) - 0.3);
      s.figures.push_back(fig);
    } else {
      s.skipped.push_back("Fig. 18: confusion.json has no mode matrices");
    }
  }
  // Fig. 17: single descriptors (their SVM bank's argmax), 2D top row, 3D bottom row.
  if (!j.descriptors.empty()) {
    const auto& d = j.descriptors;
    std::vector<std::string> names;
    for (const auto* known : {&k2d, &k3d})
      for (const auto& x : *known)
        if (d.count(x.name)) names.push_back(x.name);
    for (const auto& [k, v] : d)
      if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
    {
      std::vector<Json> panels;
      std::size_t n = 0;
      for (const auto& k : names) {
        const Confusion c = confusionOf(d.at(k), classes);
        n = c.classes.size();
        panels.push_back(confusionPanelOf(k, c, false, false));
      }
      const int cols = std::min<int>(4, static_cast<int>(panels.size()));
      const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
      Figure fig;
      fig.id = "categorization_confusion_descriptors";
      fig.title = "Output of SVM classification per descriptor";
      fig.thesis = "Fig. 17";
      fig.caption =
          "Each descriptor's one-vs-rest SVM bank alone (argmax of the SVM outputs), pooled "
          "over splits, rows normalised; 2D descriptors first (top row), then 3D.";
      fig.sources = {f.relPath(name)};
      fig.command = kCommand;
      fig.spec = figureSpec(panels, rows, cols, panelWidth(n) * cols, (panelWidth(n) - 0.3) * rows);
      s.figures.push_back(fig);
    }
  } else {
    s.skipped.push_back("Fig. 17: confusion.json has no descriptor matrices");
  }
  if (!j.peers.empty()) {
    std::vector<Json> panels;
    std::size_t n = 0;
    for (const auto& [k, v] : j.peers) {
      const Confusion c = confusionOf(v, classes);
      n = c.classes.size();
      panels.push_back(confusionPanelOf(k, c, true, false));
    }
    Figure fig;
    fig.id = "categorization_confusion_peers";
    fig.title = "Confusion matrices of the PCL peers";
    fig.caption =
        "Beyond the dissertation: PCL ESF + SVM bank and PCL VFH + 1-NN on the same splits "
        "(docs/categorization.md), pooled, rows normalised.";
    fig.sources = {f.relPath(name)};
    fig.command = kCommand;
    fig.spec =
        figureSpec(panels, 1, static_cast<int>(panels.size()),
                   panelWidth(n) * static_cast<double>(panels.size()) + 1, panelWidth(n) - 0.3);
    s.figures.push_back(fig);
  }
}

void rocFigure(Section& s, Folder& f) {
  const std::string name = "roc.json";
  if (!f.has(name)) {
    s.skipped.push_back("ROC curves (Fig. 16): roc.json not in " + f.display());
    return;
  }
  const auto roc = classify::ProtocolReport::rocFromJson(f.json(name), f.path(name));
  std::vector<Series> series;
  for (const auto& m : orderedKeys(roc, kModeOrder)) {
    const learn::RocCurve& rc = roc.at(m);
    const double auc = rc.auc, eer = rc.eer;
    Series c;
    c.label = modeLabel(m) + " (AUC " + fixed(auc, 3) + ", EER " + percent(eer) + " %)";
    for (const learn::RocPoint& p : rc.points) {
      c.x.push_back(p.fpr);
      c.y.push_back(p.tpr);
    }
    c.color = modeColor(m);
    series.push_back(c);
    if (!std::isnan(eer)) {
      Series e;
      e.x = {eer};
      e.y = {1 - eer};
      e.marker = "o";
      e.linestyle = "none";
      e.color = c.color;
      series.push_back(e);
    }
  }
  Series chance;
  chance.label = "chance";
  chance.x = {0, 1};
  chance.y = {0, 1};
  chance.color = "0.6";
  chance.linestyle = ":";
  Series eer_line;
  eer_line.label = "EER line (FPR = 1 − TPR)";
  eer_line.x = {0, 1};
  eer_line.y = {1, 0};
  eer_line.color = "0.8";
  eer_line.linestyle = "--";
  series.push_back(chance);
  series.push_back(eer_line);
  Figure fig;
  fig.id = "categorization_roc";
  fig.title = "ROC curves for both modalities separately and combined";
  fig.thesis = "Fig. 16";
  fig.caption =
      "One-vs-rest ROC of every (test view, class) score of a mode, pooled over splits; "
      "dots mark the equal-error rate. The dissertation's EERs: 2D 12.0 %, 3D 8.7 %, "
      "combined 6.2 %.";
  fig.sources = {f.relPath(name)};
  fig.command = kCommand;
  Json p = linesPanel("", "false positive rate", "true positive rate", series,
                      std::make_pair(0.0, 1.0), "lower right");
  p["xlim"] = {0.0, 1.0};
  fig.spec = figureSpec({p}, 1, 1, 6.0, 5.6, "ROC curves (one-vs-rest, pooled)");
  s.figures.push_back(fig);
}

// Learning curves: value → mode → (mean, std) and per class.
struct Curve {
  std::string parameter;
  std::vector<std::string> classes;
  std::vector<double> values;
  std::map<std::string, std::vector<double>> mean, sd;  // mode → per value
  std::map<std::string, std::map<std::string, std::vector<double>>> cls_mean,
      cls_sd;  // mode → class
  std::vector<int> repetitions;
};

Curve curveOf(const LearningCurve& lc) {
  Curve c;
  c.parameter = lc.parameterName();
  c.classes = lc.class_names;
  const std::size_t n = lc.points.size();
  std::set<std::string> modes;
  for (const auto& p : lc.points)
    for (const auto& [m, v] : p.mode_accuracy) modes.insert(m);
  for (std::size_t i = 0; i < n; ++i) {
    const LearningCurve::Point& p = lc.points[i];
    c.values.push_back(p.value);
    c.repetitions.push_back(p.repetitions);
    for (const auto& m : modes) {
      const auto a = p.mode_accuracy.find(m);
      const bool has = a != p.mode_accuracy.end();
      c.mean[m].push_back(has ? a->second.mean : std::nan(""));
      c.sd[m].push_back(has ? a->second.std : std::nan(""));
      const auto pc = p.mode_per_class.find(m);
      if (has && pc != p.mode_per_class.end())
        for (const auto& [cls, v] : pc->second) {
          auto& cm = c.cls_mean[m][cls];
          auto& cs = c.cls_sd[m][cls];
          cm.resize(i, std::nan(""));
          cs.resize(i, std::nan(""));
          cm.push_back(v.mean);
          cs.push_back(v.std);
        }
    }
  }
  for (auto& [m, cl] : c.cls_mean)
    for (auto& [cls, v] : cl) v.resize(n, std::nan(""));
  for (auto& [m, cl] : c.cls_sd)
    for (auto& [cls, v] : cl) v.resize(n, std::nan(""));
  return c;
}

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out;
  for (double x : v) out.push_back(std::isnan(x) ? x : k * x);
  return out;
}

std::vector<Series> curveSeries(const Curve& c, const std::string* cls) {
  std::vector<Series> out;
  std::vector<std::string> ms;
  for (const auto& m : kModeOrder)
    if (c.mean.count(m)) ms.push_back(m);
  for (const auto& [m, v] : c.mean)
    if (std::find(ms.begin(), ms.end(), m) == ms.end()) ms.push_back(m);
  for (const auto& m : ms) {
    Series s;
    s.label = modeLabel(m);
    s.x = c.values;
    if (cls) {
      const auto it = c.cls_mean.find(m);
      if (it == c.cls_mean.end() || !it->second.count(*cls)) continue;
      s.y = scaled(it->second.at(*cls), 100);
      s.band = scaled(c.cls_sd.at(m).at(*cls), 100);
    } else {
      s.y = scaled(c.mean.at(m), 100);
      s.band = scaled(c.sd.at(m), 100);
    }
    for (double& b : s.band)
      if (std::isnan(b)) b = 0;
    s.color = modeColor(m);
    s.marker = "o";
    out.push_back(s);
  }
  return out;
}

void curveFigures(Section& s, Folder& f, const CategorizationExperimentResult* cat) {
  struct Which {
    const char* parameter;
    const char* file;
    const char* thesis;
    const char* id;
    const char* title;
    const char* xlabel;
  };
  const Which which[] = {
      {"train_objects", "curve_train_objects.json", "Fig. 19", "categorization_curve_train_objects",
       "Classification results for increasing number of training objects per class",
       "training objects per class"},
      {"train_views", "curve_train_views.json", "Fig. 20", "categorization_curve_train_views",
       "Classification rates for increasing number of training views per object",
       "training views per object"}};
  for (const auto& w : which) {
    std::optional<LearningCurve> lc;
    std::string source;
    if (f.has(w.file)) {
      lc = LearningCurve::fromJson(f.json(w.file), f.path(w.file));
      source = f.relPath(w.file);
    } else if (cat) {
      for (const LearningCurve& k : cat->curves)
        if (k.parameterName() == w.parameter) lc = k;
      source = f.relPath("categorization.json");
    }
    if (!lc) {
      s.skipped.push_back(std::string("learning curve ") + w.thesis +
                          (w.parameter == std::string("train_views") ? " and Fig. 21-22" : "") +
                          ": " + w.file + " not in " + f.display() +
                          " (the run used --no-curves or predates the curves)");
      continue;
    }
    const Curve c = curveOf(*lc);
    int reps =
        c.repetitions.empty() ? 0 : *std::min_element(c.repetitions.begin(), c.repetitions.end());
    Figure fig;
    fig.id = w.id;
    fig.title = w.title;
    fig.thesis = w.thesis;
    fig.caption = std::string("Normalised accuracy vs ") + w.xlabel + ", mean ± std (band) over " +
                  std::to_string(reps) + " random split(s) per point (the dissertation: 30).";
    fig.sources = {source};
    fig.command = kCommand;
    Json p = linesPanel("", w.xlabel, "normalised accuracy [%]", curveSeries(c, nullptr),
                        std::make_pair(0.0, 100.0), "lower right");
    p["xticks"] = c.values;
    fig.spec = figureSpec({p}, 1, 1, 6.4, 4.6, w.thesis + std::string(": accuracy vs ") + w.xlabel);
    s.figures.push_back(fig);
    if (std::string(w.parameter) != "train_views") continue;
    // Fig. 21 (symmetrical: cups, bottles) and Fig. 22 (asymmetrical: binders, drink cartons).
    const std::vector<std::tuple<const char*, const char*, std::vector<std::string>, const char*>>
        per = {{"Fig. 21",
                "categorization_curve_views_symmetric",
                {"cups", "bottles"},
                "Classification rates for two symmetrical object classes"},
               {"Fig. 22",
                "categorization_curve_views_asymmetric",
                {"binders", "drink_cartons"},
                "Classification rates for two asymmetrical object classes"}};
    for (const auto& [thesis, id, classes, title] : per) {
      std::vector<Json> panels;
      std::string missing;
      for (const auto& cls : classes) {
        const auto series = curveSeries(c, &cls);
        if (series.empty()) {
          missing += (missing.empty() ? "" : ", ") + cls;
          continue;
        }
        Json p2 = linesPanel(cls, w.xlabel, "accuracy [%]", series, std::make_pair(0.0, 100.0),
                             "lower right");
        p2["xticks"] = c.values;
        panels.push_back(p2);
      }
      if (!missing.empty()) {
        s.skipped.push_back(std::string(thesis) + " (" + title + "): class(es) " + missing +
                            " not in the learning curve of " + source);
        continue;
      }
      Figure g;
      g.id = id;
      g.title = title;
      g.thesis = thesis;
      g.caption =
          "Per-class accuracy vs training views per object, mean ± std over the repetitions.";
      g.sources = {source};
      g.command = kCommand;
      g.spec = figureSpec(panels, 1, static_cast<int>(panels.size()),
                          5.2 * static_cast<double>(panels.size()), 4.2, title);
      s.figures.push_back(g);
    }
  }
}

void realSection(Section& s, Folder& f, const RealMosdResult& real) {
  const std::vector<std::string>& classes = real.classes;
  Table t;
  t.id = "categorization_real_mosd";
  t.title = "Real mOSD segments classified by a model trained on synthetic views";
  t.caption =
      "Normalised accuracy [%] per mode and per class on " +
      jsonScalar(Json(real.predictions.size())) +
      " labelled real objects (sec. 2.6.4 runs this qualitatively; Fig. 23 shows examples). "
      "Training categories: " +
      jsonScalar(Json(real.training_categories)) + ".";
  t.sources = {f.relPath("categorization.json")};
  t.command = std::string(kCommand) + " --real-mosd DIR";
  t.header = {"mode", "accuracy [%]"};
  for (const auto& c : classes) t.header.push_back(c + " [%]");
  std::vector<Json> panels;
  for (const auto& m : orderedKeys(real.modes, {"2d+3d", "3d", "2d"})) {
    const learn::ConfusionMatrix& cm = real.modes.at(m);
    std::vector<std::string> row = {m, percent(cm.normalizedAccuracy())};
    for (double a : cm.perClassAccuracy()) row.push_back(std::isnan(a) ? "–" : percent(a));
    t.rows.push_back(row);
    panels.push_back(confusionPanelOf(modeLabel(m), confusionOf(cm, classes), true, false));
  }
  s.tables.push_back(t);
  Figure fig;
  fig.id = "categorization_real_confusion";
  fig.title = "Real mOSD segments: confusion matrices";
  fig.caption =
      "Beyond the dissertation's qualitative Fig. 23: every labelled object of the real "
      "clouds is one test view; rows normalised.";
  fig.sources = {f.relPath("categorization.json")};
  fig.command = t.command;
  const double n = static_cast<double>(panels.size());
  fig.spec = figureSpec(panels, 1, static_cast<int>(panels.size()), 4.2 * n + 0.5, 3.8);
  s.figures.push_back(fig);
}

}  // namespace

std::optional<Section> readCategorization(Folder& f) {
  std::optional<CategorizationExperimentResult> cat;
  std::optional<CategorizationSummary> summary;
  if (f.has("categorization.json"))
    cat = CategorizationExperimentResult::fromJson(f.json("categorization.json"),
                                                   f.path("categorization.json"));
  if (f.has("summary.json")) {
    const Json j = readJsonFile(f.path("summary.json"));
    if (CategorizationSummary::recognizes(j)) {
      summary = CategorizationSummary::fromJson(j, f.path("summary.json"));
      f.used.insert("summary.json");
    } else if (cat) {
      throw IoError(f.path("summary.json"),
                    "not the summary of the categorization experiment next to it "
                    "(no 'modes' and 'descriptors')");
    }
  }
  if (!cat && !summary) return std::nullopt;

  Section s;
  s.experiment = "categorization";
  s.dir = f.rel;
  s.title = "Categorization (chapter 2, sec. 2.6): " + f.display();
  // Table 3 from summary.json when it is there (its source), else from categorization.json.
  const CategorizationSummary res = summary ? *summary : cat->summary();
  const std::string res_name = summary ? "summary.json" : "categorization.json";
  const std::vector<std::string>& classes = res.classes;
  s.provenance.push_back(std::string("written by `") + kCommand + "`" +
                         (cat ? " (categorization.json: experiment = categorization)" : ""));
  s.provenance.push_back("random object-wise splits: " + jsonScalar(Json(res.splits)));
  s.provenance.push_back(std::to_string(classes.size()) + " classes" +
                         (classes.empty() ? std::string() : ": " + jsonScalar(Json(classes))));
  if (cat) {
    // The writer's provenance (recorded options), then the report's exclusions and timing.
    for (const char* k : {"quick", "curve_grid", "features", "peer_features"})
      if (cat->provenance.contains(k))
        s.provenance.push_back(std::string(k) + ": " + jsonScalar(cat->provenance[k]));
    const classify::ProtocolReport& rep = cat->report;
    s.provenance.push_back("excluded_classes: " + jsonScalar(Json(rep.excluded_classes)));
    s.provenance.push_back("excluded_failed_views: " + jsonScalar(Json(rep.excluded_failed_views)));
    s.provenance.push_back("train_seconds_per_split: " + jsonScalar(Json(rep.train_seconds_mean)));
  }
  if (f.has("timing.json")) {
    // Each phase's compute time, summed over the runs that computed it (a resumed run's too).
    const auto timing = CategorizationExperimentResult::timingFromJson(f.json("timing.json"),
                                                                       f.path("timing.json"));
    std::string line = "compute time [s] (timing.json):";
    double total = 0;
    for (const auto& [name, t] : timing) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " %s %.1f%s,", name.c_str(), t.seconds,
                    t.kept ? " (partly kept from an earlier run)" : "");
      line += buf;
      total += t.seconds;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, " total %.1f", total);
    s.provenance.push_back(line + buf);
  }
  s.tables.push_back(table3(res, f.relPath(res_name)));
  s.figures.push_back(table3Bars(res, f.relPath(res_name)));
  if (cat) {
    s.tables.push_back(table4(cat->report, classes, f.relPath("categorization.json")));
  } else {
    s.skipped.push_back("Table 4 (results by class): categorization.json not in " + f.display() +
                        " (summary.json has no per-class values)");
  }
  rocFigure(s, f);
  confusionFigures(s, f);
  curveFigures(s, f, cat ? &*cat : nullptr);
  if (cat && cat->real)
    realSection(s, f, *cat->real);
  else
    s.skipped.push_back("real mOSD segments (sec. 2.6.4): not in this run (no --real-mosd)");

  // The CSV twins of the JSON files and the feature files belong to this output.
  std::vector<std::string> twins;
  for (const auto& name : f.files) {
    const bool twin = name == "accuracy.csv" ||
                      (name.rfind("confusion_", 0) == 0 && name.size() > 4 &&
                       name.substr(name.size() - 4) == ".csv") ||
                      (name.rfind("roc_", 0) == 0 && name.substr(name.size() - 4) == ".csv") ||
                      name == "curve_train_objects.csv" || name == "curve_train_views.csv";
    const bool feat = name == "features.mopfeat" || name == "peers.mopfeat";
    if ((twin || feat) && !f.used.count(name)) {
      twins.push_back(name);
      f.used.insert(name);
    }
  }
  if (!twins.empty())
    s.provenance.push_back("also in this output (the same data as CSV, and the feature files): " +
                           jsonScalar(Json(twins)));
  return s;
}

}  // namespace mop::report::detail
