#include "mop/sim/turntable_set.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "mop/io/image.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/tabletop.hpp"

namespace mop::sim {

namespace {

std::string categoryOf(const Json& o) {
  return o.value("category", o.value("name", std::string()));
}

// Crop of `img` around the bounding box of `mask` (enlarged by 15 %, square), resized to a tile.
cv::Mat tileAround(const cv::Mat& img, const cv::Mat& mask, int tile) {
  cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) box = cv::Rect(0, 0, img.cols, img.rows);
  const int side = static_cast<int>(std::max(box.width, box.height) * 1.15) + 2;
  const cv::Point c(box.x + box.width / 2, box.y + box.height / 2);
  cv::Mat canvas(side, side, img.type(), cv::Scalar::all(0));
  const cv::Rect src =
      cv::Rect(c.x - side / 2, c.y - side / 2, side, side) & cv::Rect(0, 0, img.cols, img.rows);
  img(src).copyTo(
      canvas(cv::Rect(src.x - (c.x - side / 2), src.y - (c.y - side / 2), src.width, src.height)));
  cv::Mat out;
  cv::resize(canvas, out, cv::Size(tile, tile), 0, 0, cv::INTER_AREA);
  return out;
}

// Depth image → colour (near red … far blue, missing black), scaled to the masked object's range.
cv::Mat colorizeDepth(const cv::Mat& depth, const cv::Mat& mask) {
  double lo = 0, hi = 0;
  cv::Mat valid = (depth > 0) & (mask > 0);
  if (cv::countNonZero(valid) == 0) valid = depth > 0;
  cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
  lo -= 0.02;
  hi += 0.05;
  cv::Mat d8;
  depth.convertTo(d8, CV_8U, -255.0 / std::max(1e-6, hi - lo),
                  255.0 * hi / std::max(1e-6, hi - lo));
  cv::Mat c;
  cv::applyColorMap(d8, c, cv::COLORMAP_JET);
  c.setTo(cv::Scalar::all(0), depth <= 0);
  return c;
}

}  // namespace

Json TurntableSet::categoryCounts() const {
  Json cats = Json::array();
  std::map<std::string, int> counts;
  for (const auto& o : doc["objects"]) {
    const std::string c = categoryOf(o);
    if (counts[c]++ == 0) cats.push_back(c);
  }
  return {{"categories", cats}, {"instances_per_category", counts}};
}

Json capInstancesPerCategory(const Json& doc, int cap) {
  if (cap <= 0 || !doc.is_object() || !doc.contains("objects") || !doc["objects"].is_array())
    return doc;
  Json out = doc;
  out["objects"] = Json::array();
  std::map<std::string, int> seen;
  for (const auto& o : doc["objects"]) {
    if (!o.is_object()) {
      out["objects"].push_back(o);
      continue;
    }
    const Json& category = o.contains("category") ? o["category"]
                           : o.contains("name")   ? o["name"]
                                                  : Json("");
    const std::string cat = category.is_string() ? category.get<std::string>() : category.dump();
    if (seen[cat]++ < cap) out["objects"].push_back(o);
  }
  return out;
}

TurntableSet turntableSet(const TurntableSetOptions& o, std::uint64_t seed) {
  if (o.preset.empty() == o.set_file.empty())
    throw InvalidArgument("give exactly one of --preset or --set");
  requireField(o.instances >= 0, "--instances", o.instances, "must be >= 0");
  TurntableSet s;
  if (!o.preset.empty()) {
    if (o.preset == "mpi-ipa")
      s.doc = mpiIpaObjectSet(o.instances, seed);
    else if (o.preset == "shapes" || o.preset == "shapes-varied")
      s.doc = primitiveShapeObjectSet(o.instances > 0 ? o.instances : 20, seed,
                                      o.preset == "shapes-varied");
    else
      throw InvalidArgument("unknown --preset '" + o.preset +
                            "' (known: mpi-ipa, shapes, shapes-varied)");
  } else {
    s.doc = capInstancesPerCategory(readJsonFile(o.set_file), o.instances);
    s.base_dir = std::filesystem::path(o.set_file).parent_path().string();
    objectSetFromJson(s.doc, o.set_file, s.base_dir);  // validate before any output
  }
  if (!o.categories.empty()) {
    // Only the listed categories (every one must exist), in document order.
    const std::vector<std::string> wanted = options::splitList(o.categories);
    Json kept = Json::array();
    std::set<std::string> found;
    for (const auto& obj : s.doc["objects"]) {
      const std::string c = categoryOf(obj);
      if (std::find(wanted.begin(), wanted.end(), c) != wanted.end()) {
        kept.push_back(obj);
        found.insert(c);
      }
    }
    for (const auto& w : wanted)
      if (!found.count(w)) throw InvalidArgument("--categories: no category '" + w + "'");
    s.doc["objects"] = kept;
  }
  return s;
}

void writeTurntableContactSheet(const std::string& dataset, const std::string& png, int k) {
  io::DatasetReader reader(dataset);
  const int tile = 128, label_w = 150;
  std::vector<cv::Mat> rows;
  for (const auto& cat : reader.info().categories) {
    cv::Mat row(tile, label_w + 2 * k * tile, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(row, cat.name, cv::Point(6, tile / 2 + 6), cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    int col = 0;
    for (const auto& inst : cat.instances) {
      if (col >= k) break;
      const io::ViewKey key{cat.name, inst.name, 0};
      const auto views = reader.views();
      if (std::find(views.begin(), views.end(), key) == views.end()) continue;
      const io::ViewRecord v = reader.readView(key);
      const cv::Mat& color = v.color.begin()->second;
      const cv::Mat cmask =
          v.mask.count(v.color.begin()->first) ? v.mask.at(v.color.begin()->first) : cv::Mat();
      tileAround(color, cmask.empty() ? cv::Mat(color.size(), CV_8U, cv::Scalar(255)) : cmask, tile)
          .copyTo(row(cv::Rect(label_w + 2 * col * tile, 0, tile, tile)));
      if (!v.depth.empty()) {
        const cv::Mat& d = v.depth.begin()->second;
        // The depth sensor's mask; a registered depth image (Kinect) shares the colour mask.
        const cv::Mat dmask = v.mask.count(v.depth.begin()->first)
                                  ? v.mask.at(v.depth.begin()->first)
                              : (!cmask.empty() && cmask.size() == d.size())
                                  ? cmask
                                  : cv::Mat(d.size(), CV_8U, cv::Scalar(255));
        tileAround(colorizeDepth(d, dmask), dmask, tile)
            .copyTo(row(cv::Rect(label_w + (2 * col + 1) * tile, 0, tile, tile)));
      }
      ++col;
    }
    rows.push_back(row);
  }
  if (rows.empty()) throw DataError(dataset + ": no categories for a contact sheet");
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  io::writeImageAtomic(png, sheet, 6);
}

Json runTurntable(const TurntableRun& given, const ProgressOptions& progress) {
  TurntableRun run = given;
  if (run.out.empty() && run.dump_set.empty())
    throw InvalidArgument("synth turntable: --out DIR is required");
  if (!run.contact_sheet.empty() && run.out.empty())
    throw InvalidArgument("synth turntable: --contact-sheet needs --out");
  TurntableSet set;
  try {
    set = turntableSet(run.set, run.seed);
    run.rig.randomize = parseTurntableRandomization(run.randomize);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("synth turntable: ") + e.what());
  }
  if (!run.dump_set.empty()) writeObjectSet(run.dump_set, set.doc);
  Json result{{"objects", set.doc["objects"].size()}};
  if (!run.out.empty()) {
    const TurntableRunSummary s =
        writeTurntableDataset(set.doc, set.base_dir, run.out, run.rig, run.seed, progress);
    result = s.toJson();
    result["dataset"] = run.out;
    result["views_per_s"] = s.seconds > 0 ? s.views_written / s.seconds : 0.0;
    result.update(set.categoryCounts());
  }
  if (!run.dump_set.empty()) result["object_set"] = run.dump_set;
  if (!run.contact_sheet.empty()) {
    writeTurntableContactSheet(run.out, run.contact_sheet, run.sheet_instances);
    result["contact_sheet"] = run.contact_sheet;
  }
  return result;
}

}  // namespace mop::sim
