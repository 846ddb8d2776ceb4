#include "mop/scene/evaluate_segmentation.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <regex>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/pcd.hpp"

namespace mop::scene {

namespace fs = std::filesystem;

void EvaluateSegmentationOptions::validate() const {
  segmentation.validate();
  if (peers) {
    euclidean.validate();
    lccp.validate();
  }
}

void MethodEvaluation::add(CloudEvaluation c) {
  summary[c.subset] += c.score;
  summary["all"] += c.score;
  clouds.push_back(std::move(c));
}

Json MethodEvaluation::toJson() const {
  Json cl = Json::array();
  for (const auto& c : clouds) {
    Json j = scene::toJson(c.score);
    j["file"] = c.file;
    j["subset"] = c.subset;
    if (c.details) {
      Json d = Json::array();
      for (const auto& m : *c.details) d.push_back(scene::toJson(m));
      j["object_details"] = std::move(d);
    }
    cl.push_back(std::move(j));
  }
  Json sum = Json::object();
  for (const auto& [name, s] : summary) sum[name] = scene::toJson(s, true);
  return {{"clouds", cl}, {"summary", sum}};
}

MethodEvaluation MethodEvaluation::fromJson(const Json& j, const std::string& where) {
  MethodEvaluation m;
  const Json& cl = requireJson<Json>(j, "clouds", where);
  if (!cl.is_array()) throw IoError(where, "field 'clouds': expected an array");
  for (std::size_t i = 0; i < cl.size(); ++i) {
    const std::string w = where + ": clouds[" + std::to_string(i) + "]";
    CloudEvaluation c;
    c.file = requireJson<std::string>(cl[i], "file", w);
    c.subset = requireJson<std::string>(cl[i], "subset", w);
    c.score = segmentationScoreFromJson(cl[i], w);
    if (cl[i].contains("object_details")) {
      const Json& d = cl[i].at("object_details");
      if (!d.is_array()) throw IoError(w, "field 'object_details': expected an array");
      c.details.emplace();
      for (std::size_t k = 0; k < d.size(); ++k)
        c.details->push_back(
            objectMatchFromJson(d[k], w + ": object_details[" + std::to_string(k) + "]"));
    }
    m.clouds.push_back(std::move(c));
  }
  const Json& sum = requireJson<Json>(j, "summary", where);
  if (!sum.is_object()) throw IoError(where, "field 'summary': expected an object");
  for (const auto& [name, v] : sum.items())
    m.summary[name] = segmentationScoreFromJson(v, where + ": summary." + name);
  return m;
}

std::string SegmentationEvaluation::summaryText() const {
  std::vector<std::string> order = sceneSubsets();
  order.push_back("all");
  std::ostringstream out;
  out << std::left << std::setw(12) << "subset" << std::setw(15) << "method" << std::right
      << std::setw(8) << "objects" << std::setw(7) << "found" << std::setw(8) << "recall"
      << std::setw(8) << "prec." << std::setw(6) << "over" << std::setw(6) << "under"
      << std::setw(8) << "mIoU" << std::setw(9) << "ms"
      << "\n";
  auto row = [&](const std::string& subset, const std::string& method, const MethodEvaluation& m) {
    auto it = m.summary.find(subset);
    if (it == m.summary.end()) return;
    const auto& s = it->second;
    out << std::left << std::setw(12) << subset << std::setw(15) << method << std::right
        << std::setw(8) << s.objects << std::setw(7) << s.found << std::fixed
        << std::setprecision(3) << std::setw(8) << s.recall() << std::setw(8) << s.precision()
        << std::setw(6) << s.over_segmented << std::setw(6) << s.under_segmented << std::setw(8)
        << s.meanIou() << std::setprecision(1) << std::setw(9) << s.msPerCloud() << "\n";
  };
  for (const auto& sub : order) {
    row(sub, "mop_meanshift", ours);
    for (const auto& [name, m] : peers) row(sub, name, m);
  }
  return out.str();
}

Json SegmentationEvaluation::toJson() const {
  Json doc = ours.toJson();
  doc["format"] = kSegmentationEvaluationFormat;
  doc["version"] = kSegmentationEvaluationVersion;
  doc["options"] = scene::toJson(options);
  doc["peers"] = Json::object();
  for (const auto& [name, m] : peers) doc["peers"][name] = m.toJson();
  return doc;
}

SegmentationEvaluation SegmentationEvaluation::fromJson(const Json& j, const std::string& file) {
  requireResultFormat(j, kSegmentationEvaluationFormat, kSegmentationEvaluationVersion, file,
                      "mop eval-seg DIR --json");
  SegmentationEvaluation e;
  e.ours = MethodEvaluation::fromJson(j, file);
  e.options = tableTopOptionsFromJson(requireJson<Json>(j, "options", file), file + ": options");
  const Json& peers = requireJson<Json>(j, "peers", file);
  if (!peers.is_object()) throw IoError(file, "field 'peers': expected an object");
  for (const auto& [name, m] : peers.items())
    e.peers[name] = MethodEvaluation::fromJson(m, file + ": peers." + name);
  return e;
}

namespace {

int cloudNumber(const std::string& name) {
  static const std::regex re(R"((\d+))");
  std::smatch m;
  return std::regex_search(name, m, re) ? std::stoi(m[1]) : -1;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<std::string> listSceneClouds(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return {path};
  requireDirectory(path);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(path))
    if (e.is_regular_file() && e.path().extension() == ".pcd") files.push_back(e.path().string());
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    const std::string fa = fs::path(a).filename().string(), fb = fs::path(b).filename().string();
    const int na = cloudNumber(fa), nb = cloudNumber(fb);
    return na != nb ? na < nb : fa < fb;
  });
  if (files.empty()) throw IoError(path, "no .pcd clouds in this directory");
  return files;
}

const std::vector<std::string>& syntheticSceneKinds() {
  static const std::vector<std::string> k = {"boxes",     "stacked", "occluded",
                                             "cylinders", "mixed",   "complex"};
  return k;
}

std::string sceneSubset(const std::string& filename) {
  const std::string base = fs::path(filename).filename().string();
  const std::string mosd = mosdSubset(base);
  if (mosd != "other") return mosd;
  static const std::regex re(R"(^([a-z]+)\d+\.pcd$)");
  std::smatch m;
  if (std::regex_match(base, m, re)) {
    const auto& kinds = syntheticSceneKinds();
    if (std::find(kinds.begin(), kinds.end(), m[1].str()) != kinds.end()) return m[1];
  }
  return "other";
}

std::vector<std::string> sceneSubsets() {
  std::vector<std::string> s = mosdSubsets();
  for (const auto& k : syntheticSceneKinds())
    if (std::find(s.begin(), s.end(), k) == s.end()) s.push_back(k);
  s.push_back("other");
  return s;
}

SegmentationEvaluation evaluateSegmentation(const std::vector<std::string>& files,
                                            const EvaluateSegmentationOptions& options,
                                            const ProgressOptions& progress_options) {
  options.validate();
  // Every header first: a bad or unlabelled file fails before any (long) work.
  for (const std::string& file : files)
    if (!io::readPcdHeader(file).hasField("label"))
      throw IoError(file, "no 'label' field: not a labelled (mOSD) cloud");

  SegmentationEvaluation out;
  out.options = options.segmentation;
  Progress progress("eval-seg", files.size(), progress_options);
  for (const std::string& file : files) {
    const io::LabelledCloud in = io::readPcd(file);
    const std::vector<int> ids = mosdObjectIds(in.labels);
    const std::string name = fs::path(file).filename().string();
    // Scores one method's candidates on this cloud.
    auto score = [&](const std::vector<std::vector<int>>& candidates, double ms) {
      CloudEvaluation c{name, sceneSubset(name), scoreSegmentation(ids, candidates), std::nullopt};
      c.score.ms = ms;
      if (options.details) c.details = matchObjects(ids, candidates);
      return c;
    };

    auto t0 = std::chrono::steady_clock::now();
    const TableTopScene s = segmentTableTop(*in.cloud, options.segmentation);
    const double ms = msSince(t0);
    std::vector<std::vector<int>> cand;
    for (const auto& c : s.candidates) cand.push_back(c.indices);
    out.ours.add(score(cand, ms));
    if (options.peers) {
      t0 = std::chrono::steady_clock::now();
      cand = pclEuclideanSegmentation(*in.cloud, options.euclidean);
      out.peers["pcl_euclidean"].add(score(cand, msSince(t0)));
      t0 = std::chrono::steady_clock::now();
      cand = pclLccpSegmentation(*in.cloud, options.lccp);
      out.peers["pcl_lccp"].add(score(cand, msSince(t0)));
    }
    progress.advance();
  }
  progress.finish();
  return out;
}

}  // namespace mop::scene
