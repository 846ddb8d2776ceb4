// mop::report: finding the experiment outputs, the figure-specification helpers, writing the
// report directory atomically.

#include "mop/report/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "mop/core/check.hpp"
#include "mop/core/files.hpp"
#include "mop/report/plotter.hpp"
#include "sources.hpp"

namespace mop::report {

namespace fs = std::filesystem;

void ReportOptions::validate() const {
  requireField(!python.empty(), "ReportOptions.python", "\"\"", "must name an interpreter");
  requireField(dpi >= 30 && dpi <= 600, "ReportOptions.dpi", dpi, "must be in [30, 600]");
  requireField(max_depth >= 0 && max_depth <= 4, "ReportOptions.max_depth", max_depth,
               "must be in [0, 4]");
  requireField(max_mosaic_images >= 1, "ReportOptions.max_mosaic_images", max_mosaic_images,
               "must be >= 1");
}

namespace detail {

std::string Folder::display() const {
  return rel == "." ? std::filesystem::path(abs).filename().string() : rel;
}

Json Folder::json(const std::string& name) {
  used.insert(name);
  return readJsonFile(path(name));
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string percent(double fraction, int digits) {
  return std::isnan(fraction) ? "–" : fixed(100 * fraction, digits);
}

std::string percentPm(double mean, double sd) {
  if (std::isnan(mean)) return "–";
  return std::isnan(sd) ? percent(mean) : percent(mean) + " ± " + percent(sd);
}

std::string jsonScalar(const Json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_array()) {
    std::string s;
    for (const auto& v : j) s += (s.empty() ? "" : ", ") + jsonScalar(v);
    return s.empty() ? "(none)" : s;
  }
  if (j.is_number_float()) return fixed(j.get<double>(), 3);
  if (j.is_object()) {
    std::string s;
    for (const auto& [k, v] : j.items()) s += (s.empty() ? "" : "; ") + k + " = " + jsonScalar(v);
    return s.empty() ? "(none)" : s;
  }
  return j.dump();
}

namespace {
Json nanToNull(double v) { return std::isnan(v) ? Json(nullptr) : Json(v); }
Json vec(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(nanToNull(x));
  return a;
}
}  // namespace

Json linesPanel(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                const std::vector<Series>& series, std::optional<std::pair<double, double>> ylim,
                const std::string& legend) {
  Json ss = Json::array();
  for (const auto& s : series) {
    Json j = {{"x", vec(s.x)}, {"y", vec(s.y)}};
    if (!s.label.empty()) j["label"] = s.label;
    if (!s.band.empty()) j["band"] = vec(s.band);
    if (!s.color.empty()) j["color"] = s.color;
    if (!s.marker.empty()) j["marker"] = s.marker;
    if (!s.linestyle.empty()) j["linestyle"] = s.linestyle;
    ss.push_back(j);
  }
  Json p = {{"type", "lines"},  {"title", title}, {"xlabel", xlabel},
            {"ylabel", ylabel}, {"series", ss},   {"legend", legend}};
  if (ylim) p["ylim"] = {ylim->first, ylim->second};
  return p;
}

Json confusionPanel(const std::string& title, const std::vector<std::vector<double>>& counts,
                    const std::vector<std::string>& row_labels,
                    const std::vector<std::string>& col_labels, bool annotate, bool colorbar) {
  Json values = Json::array(), text = Json::array();
  for (const auto& r : counts) {
    double sum = 0;
    for (double c : r) sum += c;
    Json vr = Json::array(), tr = Json::array();
    for (double c : r) {
      const double v = sum > 0 ? c / sum : 0.0;
      vr.push_back(v);
      tr.push_back(c <= 0 ? "" : (100 * v < 0.5 ? "<1" : fixed(100 * v, 0)));
    }
    values.push_back(vr);
    text.push_back(tr);
  }
  Json p = {
      {"type", "matrix"},         {"title", title}, {"values", values}, {"row_labels", row_labels},
      {"col_labels", col_labels}, {"vmin", 0.0},    {"vmax", 1.0}};
  if (annotate) {
    p["text"] = text;
    p["text_size"] = row_labels.size() > 16 ? 5 : (row_labels.size() <= 6 ? 10 : 7);
  }
  if (col_labels.size() <= 6) p["xrotation"] = 0;
  if (colorbar) p["colorbar"] = "fraction of the row";
  return p;
}

Json barsPanel(const std::string& title, const std::string& ylabel,
               const std::vector<std::string>& categories,
               const std::vector<std::pair<std::string, std::vector<double>>>& groups,
               const std::vector<std::vector<double>>& errors,
               std::optional<std::pair<double, double>> ylim) {
  Json gs = Json::array();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    Json g = {{"label", groups[i].first}, {"values", vec(groups[i].second)}};
    if (i < errors.size() && !errors[i].empty()) g["errors"] = vec(errors[i]);
    gs.push_back(g);
  }
  Json p = {{"type", "bars"},
            {"title", title},
            {"ylabel", ylabel},
            {"categories", categories},
            {"groups", gs}};
  if (ylim) p["ylim"] = {ylim->first, ylim->second};
  return p;
}

Json figureSpec(const std::vector<Json>& panels, int rows, int cols, double width_in,
                double height_in, const std::string& title) {
  Json f = {{"panels", panels}, {"grid", {rows, cols}}, {"size", {width_in, height_in}}};
  if (!title.empty()) f["title"] = title;
  return f;
}

std::vector<std::vector<double>> countRows(const Eigen::MatrixXd& counts) {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(counts.rows()));
  for (Eigen::Index i = 0; i < counts.rows(); ++i)
    for (Eigen::Index j = 0; j < counts.cols(); ++j)
      rows[static_cast<std::size_t>(i)].push_back(counts(i, j));
  return rows;
}

std::vector<double> perClassRecall(const std::vector<std::vector<double>>& counts) {
  std::vector<double> recall;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    double row = 0;
    for (double c : counts[i]) row += c;
    recall.push_back(row > 0 ? counts[i][i] / row : std::nan(""));
  }
  return recall;
}

double normalisedAccuracy(const std::vector<std::vector<double>>& counts) {
  double sum = 0;
  int n = 0;
  for (double r : perClassRecall(counts))
    if (!std::isnan(r)) {
      sum += r;
      ++n;
    }
  return n ? sum / n : std::nan("");
}

Series conditionStyle(const std::string& name) {
  Series s;
  const bool pf = name.rfind("pf", 0) == 0, knn = name.rfind("knn", 0) == 0;
  const bool planned = name.find("planned") != std::string::npos;
  const bool boost = name.find("boost") != std::string::npos;
  if (pf || knn) {
    s.color = pf ? (planned ? "tab:blue" : "tab:cyan") : (planned ? "tab:red" : "tab:orange");
    s.linestyle = pf ? "-" : "--";
    s.marker = boost ? "s" : "o";
  } else {
    s.marker = "o";
  }
  return s;
}

}  // namespace detail

namespace {

using detail::Folder;

// The thesis's evaluation figures and tables, and the command whose output shows them.
std::vector<ThesisItem> thesisItems() {
  return {
      {"Table 3",
       "classification performance per descriptor and mode",
       "mop experiment categorization",
       {}},
      {"Table 4", "results by class", "mop experiment categorization", {}},
      {"Fig. 16", "ROC curves 2D, 3D, combined", "mop experiment categorization", {}},
      {"Fig. 17",
       "confusion matrices of the single descriptors (SVM outputs)",
       "mop experiment categorization",
       {}},
      {"Fig. 18", "confusion matrices combined / 3D / 2D", "mop experiment categorization", {}},
      {"Fig. 19",
       "accuracy vs training objects per class",
       "mop experiment categorization (learning curves)",
       {}},
      {"Fig. 20",
       "accuracy vs training views per object",
       "mop experiment categorization (learning curves)",
       {}},
      {"Fig. 21",
       "views curve of two symmetrical classes (cups, bottles)",
       "mop experiment categorization (learning curves)",
       {}},
      {"Fig. 22",
       "views curve of two asymmetrical classes (binders, drink cartons)",
       "mop experiment categorization (learning curves)",
       {}},
      {"Fig. 23",
       "recognised object classes in table-top scenes",
       "mop scene CLOUD --model MODEL --out DIR",
       {}},
      {"Fig. 26", "in-hand segmentation examples", "mop experiment segmentation", {}},
      {"Fig. 32", "VTM confusion matrix, learned grasp", "mop experiment vtm", {}},
      {"Fig. 33", "VTM confusion matrix, object rotated by 30°", "mop experiment vtm", {}},
      {"Fig. 34", "VTM accuracy vs object rotation", "mop experiment vtm --offsets ...", {}},
      {"Fig. 41",
       "a recognition trial: eye view, planner utility on the view sphere, object probabilities",
       "mop active recognize MEMORY --object NAME --viz DIR",
       {}},
      {"Fig. 43", "iteration accuracy of the recognition conditions", "mop experiment active", {}},
      {"Fig. 44", "iteration entropy of the recognition conditions", "mop experiment active", {}},
      {"Fig. 45",
       "accuracy after the last iteration vs grasp rotation",
       "mop experiment rotation",
       {}},
      {"Fig. 47",
       "recognition accuracy on the iCub's object sets",
       "mop experiment active --world sim --set office8|teaboxes|cups-dots",
       {}},
      {"Fig. 48", "accuracy per object after the last iteration", "mop experiment active", {}},
      {"Fig. 49", "viewpoints visited during recognition trials", "mop experiment active", {}},
  };
}

bool isReportDir(const fs::path& d) {
  std::error_code ec;
  if (!fs::is_regular_file(d / "report.json", ec)) return false;
  try {
    const Json j = readJsonFile((d / "report.json").string());
    return j.is_object() && j.value("format", "") == "mop-report";
  } catch (const Error&) {
    return false;
  }
}

void listFolders(const fs::path& root, const fs::path& d, int depth, int max_depth,
                 std::vector<fs::path>& out) {
  out.push_back(d);
  if (depth >= max_depth) return;
  std::vector<fs::path> subs;
  for (const auto& e : fs::directory_iterator(d)) {
    std::error_code ec;
    if (!e.is_directory(ec)) continue;
    const std::string n = e.path().filename().string();
    if (n.empty() || n[0] == '.') continue;  // hidden, and our own temporary folders
    if (isReportDir(e.path())) continue;     // a previous report
    subs.push_back(e.path());
  }
  std::sort(subs.begin(), subs.end());
  for (const auto& s : subs) listFolders(root, s, depth + 1, max_depth, out);
}

std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out;
}

}  // namespace

Report collectReport(const std::string& dir, const ReportOptions& options) {
  options.validate();
  requireDirectory(dir);
  const fs::path root = fs::absolute(dir).lexically_normal();
  std::vector<fs::path> folders;
  listFolders(root, root, 0, options.max_depth, folders);
  Report r;
  r.input_dir = root.string();
  std::vector<std::string> known_json = {
      "categorization.json",   "summary.json", "active.json",
      "rotation.json",         "vtm.json",     "segmentation_inhand.json",
      "confusion.json",        "roc.json",     "curve_train_objects.json",
      "curve_train_views.json"};
  for (const auto& d : folders) {
    Folder f;
    f.abs = d.string();
    const fs::path rel = d.lexically_relative(root);
    f.rel = rel.empty() ? "." : rel.string();
    for (const auto& e : fs::directory_iterator(d)) {
      std::error_code ec;
      if (e.is_regular_file(ec)) f.files.insert(e.path().filename().string());
    }
    std::vector<Section> found;
    for (auto reader : {detail::readCategorization, detail::readActive, detail::readRotation,
                        detail::readVtm, detail::readSegmentation})
      if (auto s = reader(f)) found.push_back(std::move(*s));
    if (auto s = detail::readScenes(f, options.max_mosaic_images)) found.push_back(std::move(*s));
    if (auto s = detail::readTrial(f, options.max_mosaic_images)) found.push_back(std::move(*s));
    // Other JSON files: eval-seg outputs, or reported as not recognised.
    for (const auto& n : f.files) {
      if (f.used.count(n) || fs::path(n).extension() != ".json") continue;
      Json doc;
      try {
        doc = readJsonFile(f.path(n));
      } catch (const IoError& e) {
        if (std::find(known_json.begin(), known_json.end(), n) != known_json.end()) throw;
        r.skipped.push_back(f.relPath(n) + ": skipped: not valid JSON (" + e.problem() + ")");
        f.used.insert(n);
        continue;
      }
      if (auto s = detail::readEvalSeg(f, n, doc)) {
        f.used.insert(n);
        found.push_back(std::move(*s));
      }
    }
    for (auto& s : found) r.sections.push_back(std::move(s));
    std::vector<std::string> unused;
    for (const auto& n : f.files)
      if (!f.used.count(n)) unused.push_back(n);
    if (!unused.empty() && (!found.empty() || f.rel == "."))
      r.skipped.push_back(f.rel +
                          ": not used by the report (not an experiment output the report reads): " +
                          detail::jsonScalar(Json(unused)));
    else if (!unused.empty())
      r.skipped.push_back(
          f.rel + ": no recognised experiment output; files: " + detail::jsonScalar(Json(unused)));
  }
  if (r.sections.empty())
    throw DataError(
        root.string() + ": no experiment output found (looked in it and " +
        std::to_string(options.max_depth) +
        " level(s) of subfolders for categorization.json / summary.json (mop experiment "
        "categorization), active.json, rotation.json, vtm.json, segmentation_inhand.json, "
        "mop eval-seg --json files, mop scene --out files and mop active recognize --viz "
        "folders)");
  // Unique ids: outputs of the same kind in several folders get the folder name appended.
  std::set<std::string> ids;
  auto unique = [&ids](std::string& id, const std::string& dir) {
    std::string u = id;
    if (ids.count(u)) u = id + "_" + sanitize(dir);
    for (int k = 2; ids.count(u); ++k) u = id + "_" + sanitize(dir) + "_" + std::to_string(k);
    id = u;
    ids.insert(id);
  };
  for (auto& s : r.sections) {
    for (auto& fig : s.figures) unique(fig.id, s.dir);
    for (auto& t : s.tables) unique(t.id, s.dir);
  }
  r.coverage = thesisItems();
  for (auto& item : r.coverage)
    for (const auto& s : r.sections) {
      auto matches = [&](const std::string& refs) {
        // "Fig. 43, 44" covers Fig. 43 and Fig. 44.
        if (refs == item.ref) return true;
        const std::string prefix = item.ref.substr(0, item.ref.find(' ') + 1);
        if (refs.rfind(prefix, 0) != 0) return false;
        const std::string num = item.ref.substr(prefix.size());
        std::string rest = refs.substr(prefix.size());
        std::size_t pos = 0;
        while (pos < rest.size()) {
          const std::size_t comma = rest.find(',', pos);
          std::string tok =
              rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
          tok.erase(0, tok.find_first_not_of(' '));
          if (tok == num) return true;
          if (comma == std::string::npos) break;
          pos = comma + 1;
        }
        return false;
      };
      for (const auto& fig : s.figures)
        if (matches(fig.thesis)) item.shown_by.push_back(fig.id);
      for (const auto& t : s.tables)
        if (matches(t.thesis)) item.shown_by.push_back(t.id);
    }
  return r;
}

Json Report::toJson() const {
  Json j = {{"format", "mop-report"}, {"version", 1}, {"input_dir", input_dir}};
  Json secs = Json::array();
  for (const auto& s : sections) {
    Json figs = Json::array(), tabs = Json::array();
    for (const auto& f : s.figures)
      figs.push_back({{"id", f.id},
                      {"title", f.title},
                      {"thesis", f.thesis},
                      {"png", "figures/" + f.id + ".png"},
                      {"data", f.spec.is_null() ? Json(nullptr) : Json("data/" + f.id + ".json")},
                      {"sources", f.sources},
                      {"command", f.command}});
    for (const auto& t : s.tables)
      tabs.push_back({{"id", t.id},
                      {"title", t.title},
                      {"thesis", t.thesis},
                      {"sources", t.sources},
                      {"command", t.command},
                      {"header", t.header},
                      {"rows", t.rows}});
    secs.push_back({{"experiment", s.experiment},
                    {"dir", s.dir},
                    {"title", s.title},
                    {"provenance", s.provenance},
                    {"figures", figs},
                    {"tables", tabs},
                    {"skipped", s.skipped}});
  }
  j["sections"] = secs;
  j["skipped"] = skipped;
  Json cov = Json::array();
  for (const auto& c : coverage)
    cov.push_back({{"ref", c.ref},
                   {"description", c.description},
                   {"command", c.command},
                   {"shown_by", c.shown_by}});
  j["thesis_coverage"] = cov;
  return j;
}

namespace {

std::string uniqueSuffix() {
  std::random_device rd;
  return std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
}

// An existing out_dir may be replaced only when it is empty or a mop report.
void checkReplaceable(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec))
    throw IoError(out.string(), "exists and is not a directory; not overwritten");
  if (fs::is_empty(out, ec) || isReportDir(out)) return;
  throw IoError(out.string(),
                "exists and is not a mop report directory (no report.json); not overwritten");
}

}  // namespace

Report writeReport(const std::string& dir, const std::string& out_dir,
                   const ReportOptions& options) {
  options.validate();
  const fs::path out = fs::absolute(out_dir).lexically_normal();
  checkReplaceable(out);
  Report r = collectReport(dir, options);
  const fs::path parent = out.parent_path();
  fs::create_directories(parent);
  const fs::path tmp = parent / ("." + out.filename().string() + ".tmp-" + uniqueSuffix());
  try {
    fs::create_directories(tmp / "figures");
    fs::create_directories(tmp / "data");
    Json spec = {{"dpi", options.dpi}, {"figures", Json::array()}};
    for (const auto& s : r.sections)
      for (const auto& f : s.figures) {
        const std::string png = "figures/" + f.id + ".png";
        if (!f.spec.is_null()) {
          Json fj = f.spec;
          fj["file"] = png;
          writeJsonFile((tmp / "data" / (f.id + ".json")).string(),
                        {{"format", "mop-report-figure"},
                         {"version", 1},
                         {"id", f.id},
                         {"title", f.title},
                         {"thesis", f.thesis},
                         {"sources", f.sources},
                         {"command", f.command},
                         {"figure", fj}});
          spec["figures"].push_back(fj);
        } else {
          if (f.image.empty())
            throw DataError("report figure " + f.id + ": neither a plot nor an image");
          std::vector<uchar> bytes;
          if (!cv::imencode(".png", f.image, bytes))
            throw IoError((tmp / png).string(), "could not encode PNG");
          writeTextAtomic((tmp / png).string(), std::string(bytes.begin(), bytes.end()));
        }
      }
    if (!spec["figures"].empty())
      plotWithMatplotlib(spec, (tmp / "data").string(), tmp.string(), options.python);
    writeJsonFile((tmp / "report.json").string(), r.toJson());
    writeTextAtomic((tmp / "report.html").string(), renderHtml(r));
    // Into place: a previous report is moved aside first and removed afterwards.
    checkReplaceable(out);
    std::error_code ec;
    fs::path old;
    if (fs::exists(out, ec)) {
      old = parent / ("." + out.filename().string() + ".old-" + uniqueSuffix());
      fs::rename(out, old);
    }
    fs::rename(tmp, out);
    if (!old.empty()) fs::remove_all(old, ec);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return r;
}

}  // namespace mop::report
