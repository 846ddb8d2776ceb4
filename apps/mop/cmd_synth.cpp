// mop synth turntable|inhand …: generate data with the simulator.
//
// This file owns the shared `synth` command and its `turntable` part; the in-hand rig adds its
// own `inhand` sub-subcommand to synthCommand(app) from its own file.

#include <algorithm>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "cli.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/dataset.hpp"
#include "mop/io/image.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/tabletop.hpp"
#include "mop/sim/turntable.hpp"

namespace mop::cli {

CLI::App* synthCommand(CLI::App& app) { return topCommand(app, "synth"); }

// ---- mop synth turntable
// -------------------------------------------------------------------------

namespace {

struct TurntableArgs {
  std::string preset;
  std::string set_file;
  int instances = 0;
  int views = 36;
  double scale = 1.0;
  std::uint64_t seed = 1;
  std::string out;
  std::string dump_set;
  std::string contact_sheet;
  int sheet_instances = 3;
  std::string sensor = "tof";
  std::string randomize;
  std::string categories;
  bool json = false;
};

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

// One row per category: label, then (colour, ToF depth) of view 0 for up to `k` instances.
void writeContactSheet(const std::string& dataset, const std::string& png, int k) {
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

// Keeps at most `cap` objects per category (cap <= 0: all), in document order.
Json capInstances(const Json& doc, int cap) {
  // A malformed document is returned as it is: objectSetFromJson names the problem.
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

void runTurntable(const TurntableArgs& a, const GlobalOptions& g) {
  if (a.preset.empty() == a.set_file.empty())
    throw UsageError("synth turntable: give exactly one of --preset or --set");
  if (a.out.empty() && a.dump_set.empty())
    throw UsageError("synth turntable: --out DIR is required");
  if (a.instances < 0) throw UsageError("synth turntable: --instances must be >= 0");
  Json doc;
  std::string base_dir;
  if (!a.preset.empty()) {
    if (a.preset == "mpi-ipa")
      doc = sim::mpiIpaObjectSet(a.instances, a.seed);
    else if (a.preset == "shapes")
      doc = sim::primitiveShapeObjectSet(a.instances > 0 ? a.instances : 20, a.seed);
    else
      throw UsageError("synth turntable: unknown --preset '" + a.preset +
                       "' (known: mpi-ipa, shapes)");
  } else {
    doc = capInstances(readJsonFile(a.set_file), a.instances);
    base_dir = std::filesystem::path(a.set_file).parent_path().string();
    sim::objectSetFromJson(doc, a.set_file, base_dir);  // validate before any output
  }
  if (!a.categories.empty()) {
    // Only the listed categories (every one must exist), in document order.
    const std::vector<std::string> wanted = splitList(a.categories);
    Json kept = Json::array();
    std::set<std::string> found;
    for (const auto& o : doc["objects"]) {
      const std::string c = o.value("category", o.value("name", std::string()));
      if (std::find(wanted.begin(), wanted.end(), c) != wanted.end()) {
        kept.push_back(o);
        found.insert(c);
      }
    }
    for (const auto& w : wanted)
      if (!found.count(w))
        throw UsageError("synth turntable: --categories: no category '" + w + "'");
    doc["objects"] = kept;
  }
  sim::TurntableRigOptions rig;
  rig.views = a.views;
  rig.scale = a.scale;
  try {
    rig.sensor = sim::parseTurntableSensor(a.sensor);
    rig.randomize = sim::parseTurntableRandomization(a.randomize);
  } catch (const InvalidArgument& e) {
    throw UsageError(std::string("synth turntable: ") + e.what());
  }
  if (!a.dump_set.empty()) sim::writeObjectSet(a.dump_set, doc);
  Json result{{"objects", doc["objects"].size()}};
  if (!a.out.empty()) {
    const sim::TurntableRunSummary s =
        sim::writeTurntableDataset(doc, base_dir, a.out, rig, a.seed, g.progress());
    result = s.toJson();
    result["dataset"] = a.out;
    result["views_per_s"] = s.seconds > 0 ? s.views_written / s.seconds : 0.0;
    Json cats = Json::array();
    std::map<std::string, int> counts;
    for (const auto& o : doc["objects"]) {
      const std::string c = o.value("category", o.value("name", std::string()));
      if (counts[c]++ == 0) cats.push_back(c);
    }
    result["categories"] = cats;
    result["instances_per_category"] = counts;
  }
  if (!a.dump_set.empty()) result["object_set"] = a.dump_set;
  if (!a.contact_sheet.empty()) {
    if (a.out.empty()) throw UsageError("synth turntable: --contact-sheet needs --out");
    writeContactSheet(a.out, a.contact_sheet, a.sheet_instances);
    result["contact_sheet"] = a.contact_sheet;
  }
  if (a.json) printJson(result);
}

}  // namespace

void registerSynthTurntableCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = synthCommand(app)->add_subcommand("turntable",
                                                "render the turntable dataset of sec. 2.3 (stereo "
                                                "colour + time-of-flight, or a Kinect; 36 views "
                                                "per object)");
  auto a = std::make_shared<TurntableArgs>();
  cmd->add_option("--preset", a->preset,
                  "built-in object library: mpi-ipa (the 18 classes of Table 1), or shapes "
                  "(boxes and cylinders of random size and print, --instances of each, "
                  "default 20)");
  cmd->add_option("--set", a->set_file,
                  "object-set JSON file (docs/formats.md) instead of a preset");
  cmd->add_option("--instances", a->instances,
                  "at most N instances per class (0 = all, Table 1's counts)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--views", a->views, "views per object, evenly spaced over 360 deg")
      ->check(CLI::Range(1, 3600));
  cmd->add_option("--scale", a->scale,
                  "image size factor for every sensor (1 = 1388x1038 colour, 204x204 ToF)")
      ->check(CLI::Range(0.02, 4.0));
  cmd->add_option("--seed", a->seed, "random seed (object draws and sensor noise)");
  cmd->add_option("--out", a->out,
                  "output dataset directory (resumes when it already holds this dataset)");
  cmd->add_option("--dump-set", a->dump_set, "also write the object set as JSON to this file");
  cmd->add_option(
      "--contact-sheet", a->contact_sheet,
      "also write a PNG with view 0 (colour + ToF depth) of the first instances of every class");
  cmd->add_option("--sheet-instances", a->sheet_instances,
                  "instances per class on the contact sheet")
      ->check(CLI::Range(1, 20));
  cmd->add_option("--sensor", a->sensor,
                  "tof: stereo colour + time-of-flight (sec. 2.3); kinect: one registered "
                  "640x480 RGB-D camera (the Kinect model of docs/sim.md), like the real mOSD data")
      ->capture_default_str();
  cmd->add_option("--randomize", a->randomize,
                  "vary per view (seeded): lighting, distance, elevation, background, "
                  "object-color, noise; comma-separated, or all / none")
      ->capture_default_str();
  cmd->add_option("--categories", a->categories,
                  "render only these categories of the set (comma-separated)");
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([a, &g]() { runTurntable(*a, g); });
}

}  // namespace mop::cli
