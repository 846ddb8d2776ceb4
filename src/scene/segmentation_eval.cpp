#include "mop/scene/segmentation_eval.hpp"

#include <algorithm>
#include <map>
#include <regex>

#include "mop/core/error.hpp"

namespace mop::scene {

std::vector<int> mosdObjectIds(const std::vector<std::uint32_t>& labels) {
  std::vector<int> ids(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    ids[i] = labels[i] == 0 ? -1 : labels[i] < 20 ? 0 : static_cast<int>(labels[i] / 10);
  return ids;
}

std::string mosdSubset(const std::string& filename) {
  static const std::regex re(R"(^learn(\d+)\.pcd$)");
  std::smatch m;
  const std::string base = filename.substr(filename.find_last_of('/') + 1);
  if (!std::regex_match(base, m, re)) return "other";
  const int n = std::stoi(m[1]);
  if (n <= 16) return "boxes";
  if (n <= 24) return "stacked";
  if (n <= 32) return "occluded";
  if (n <= 44) return "cylindrical";
  return "other";
}

const std::vector<std::string>& mosdSubsets() {
  static const std::vector<std::string> s = {"boxes", "stacked", "occluded", "cylindrical"};
  return s;
}

SegmentationScore& SegmentationScore::operator+=(const SegmentationScore& o) {
  objects += o.objects;
  found += o.found;
  candidates += o.candidates;
  correct_candidates += o.correct_candidates;
  over_segmented += o.over_segmented;
  under_segmented += o.under_segmented;
  sum_iou += o.sum_iou;
  ms += o.ms;
  clouds += o.clouds;
  return *this;
}

SegmentationScore scoreSegmentation(const std::vector<int>& ids,
                                    const std::vector<std::vector<int>>& candidates,
                                    double iou_threshold) {
  SegmentationScore s;
  s.clouds = 1;
  // Object sizes (ids >= 1), dense object index.
  std::map<int, int> dense;
  std::vector<std::size_t> object_size;
  for (int id : ids)
    if (id >= 1) {
      auto [it, inserted] = dense.emplace(id, static_cast<int>(object_size.size()));
      if (inserted) object_size.push_back(0);
      ++object_size[it->second];
    }
  const std::size_t n_obj = object_size.size();
  s.objects = static_cast<int>(n_obj);
  s.candidates = static_cast<int>(candidates.size());
  // overlap[c][o] = |C ∩ O|
  std::vector<std::vector<std::size_t>> overlap(candidates.size(),
                                                std::vector<std::size_t>(n_obj, 0));
  for (std::size_t c = 0; c < candidates.size(); ++c)
    for (int i : candidates[c]) {
      if (i < 0 || static_cast<std::size_t>(i) >= ids.size())
        throw InvalidArgument("scoreSegmentation: candidate " + std::to_string(c) +
                              " holds point index " + std::to_string(i) + " outside [0, " +
                              std::to_string(ids.size()) + ")");
      if (ids[i] >= 1) ++overlap[c][dense[ids[i]]];
    }
  auto iou = [&](std::size_t c, std::size_t o) {
    const double inter = static_cast<double>(overlap[c][o]);
    const double uni = static_cast<double>(candidates[c].size() + object_size[o]) - inter;
    return uni > 0 ? inter / uni : 0.0;
  };
  for (std::size_t o = 0; o < n_obj; ++o) {
    double best = 0.0;
    int parts = 0;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      best = std::max(best, iou(c, o));
      if (2 * overlap[c][o] > candidates[c].size() && 10 * overlap[c][o] >= object_size[o]) ++parts;
    }
    s.sum_iou += best;
    if (best >= iou_threshold) ++s.found;
    if (parts >= 2) ++s.over_segmented;
  }
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    double best = 0.0;
    int held = 0;
    for (std::size_t o = 0; o < n_obj; ++o) {
      best = std::max(best, iou(c, o));
      if (2 * overlap[c][o] >= object_size[o]) ++held;
    }
    if (best >= iou_threshold) ++s.correct_candidates;
    if (held >= 2) ++s.under_segmented;
  }
  return s;
}

std::vector<ObjectMatch> matchObjects(const std::vector<int>& ids,
                                      const std::vector<std::vector<int>>& candidates,
                                      double iou_threshold) {
  std::map<int, std::size_t> size;
  for (int id : ids)
    if (id >= 1) ++size[id];
  std::vector<std::map<int, std::size_t>> overlap(candidates.size());
  std::map<int, std::size_t> inside;
  for (std::size_t c = 0; c < candidates.size(); ++c)
    for (int i : candidates[c]) {
      if (i < 0 || static_cast<std::size_t>(i) >= ids.size())
        throw InvalidArgument("matchObjects: candidate " + std::to_string(c) +
                              " holds point index " + std::to_string(i) + " outside [0, " +
                              std::to_string(ids.size()) + ")");
      if (ids[i] >= 1) {
        ++overlap[c][ids[i]];
        ++inside[ids[i]];
      }
    }
  std::vector<ObjectMatch> out;
  for (const auto& [id, n] : size) {
    ObjectMatch m;
    m.id = id;
    m.points = n;
    m.covered = static_cast<double>(inside[id]) / static_cast<double>(n);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const auto it = overlap[c].find(id);
      if (it == overlap[c].end()) continue;
      const double inter = static_cast<double>(it->second);
      const double iou = inter / (static_cast<double>(candidates[c].size() + n) - inter);
      if (10 * it->second >= n) ++m.pieces;
      if (iou > m.best_iou) {
        m.best_iou = iou;
        m.best_candidate = static_cast<int>(c);
      }
    }
    if (m.best_candidate >= 0)
      for (const auto& [other, k] : overlap[static_cast<std::size_t>(m.best_candidate)])
        if (other != id && 2 * k >= size[other]) m.merged_with.push_back(other);
    m.verdict = m.best_iou >= iou_threshold ? "found"
                : m.covered < 0.1           ? "missed"
                : !m.merged_with.empty()    ? "under"
                : m.pieces >= 2             ? "over"
                                            : "partial";
    out.push_back(std::move(m));
  }
  return out;
}

Json toJson(const ObjectMatch& m) {
  return {{"id", m.id},           {"points", m.points}, {"best_iou", m.best_iou},
          {"covered", m.covered}, {"pieces", m.pieces}, {"merged_with", m.merged_with},
          {"verdict", m.verdict}};
}

ObjectMatch objectMatchFromJson(const Json& j, const std::string& where) {
  ObjectMatch m;
  m.id = requireJson<int>(j, "id", where);
  m.points = requireJson<std::size_t>(j, "points", where);
  m.best_iou = requireJson<double>(j, "best_iou", where);
  m.covered = requireJson<double>(j, "covered", where);
  m.pieces = requireJson<int>(j, "pieces", where);
  m.merged_with = requireJson<std::vector<int>>(j, "merged_with", where);
  m.verdict = requireJson<std::string>(j, "verdict", where);
  return m;
}

Json toJson(const SegmentationScore& s, bool with_clouds) {
  Json j = {{"objects", s.objects},
            {"found", s.found},
            {"candidates", s.candidates},
            {"correct_candidates", s.correct_candidates},
            {"precision", s.precision()},
            {"recall", s.recall()},
            {"over_segmented", s.over_segmented},
            {"under_segmented", s.under_segmented},
            {"sum_iou", s.sum_iou},
            {"mean_iou", s.meanIou()},
            {"ms", s.msPerCloud()}};
  if (with_clouds) j["clouds"] = s.clouds;
  return j;
}

SegmentationScore segmentationScoreFromJson(const Json& j, const std::string& where) {
  SegmentationScore s;
  auto count = [&](const char* key) {
    const int v = requireJson<int>(j, key, where);
    if (v < 0) throw IoError(where, std::string("field '") + key + "': must be >= 0");
    return v;
  };
  s.objects = count("objects");
  s.found = count("found");
  s.candidates = count("candidates");
  s.correct_candidates = count("correct_candidates");
  s.over_segmented = count("over_segmented");
  s.under_segmented = count("under_segmented");
  if (s.found > s.objects) throw IoError(where, "field 'found': more than 'objects'");
  if (s.correct_candidates > s.candidates)
    throw IoError(where, "field 'correct_candidates': more than 'candidates'");
  s.sum_iou = requireJson<double>(j, "sum_iou", where);
  if (!(s.sum_iou >= 0 && s.sum_iou <= s.objects + 1e-9))
    throw IoError(where, "field 'sum_iou': must be in [0, objects]");
  s.clouds = j.contains("clouds") ? count("clouds") : 1;
  const double ms = requireJson<double>(j, "ms", where);
  if (!(ms >= 0)) throw IoError(where, "field 'ms': must be >= 0");
  s.ms = ms * s.clouds;
  requireDerivedNumber(j, "precision", s.precision(), where);
  requireDerivedNumber(j, "recall", s.recall(), where);
  requireDerivedNumber(j, "mean_iou", s.meanIou(), where);
  return s;
}

}  // namespace mop::scene
