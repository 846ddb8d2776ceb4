// mop features DATASET --out FILE: every descriptor of sec. 2.4 for every view of a mop dataset
// or of a Washington RGB-D Object Dataset folder (its turntable views).
// mop features --list [--json]: the descriptors with modality, dimension and bag-of-words flag.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "dataset_views.hpp"
#include "mop/core/error.hpp"
#include "mop/core/json.hpp"
#include "mop/core/rgbd_frame.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/feature_file.hpp"
#include "mop/features/registry.hpp"
#include "mop/fusion/tof_to_color.hpp"
#include "mop/io/dataset.hpp"
#include "mop/io/washington.hpp"

namespace mop::cli {

namespace {

// Organized points (CV_32FC3, NaN = missing) of a depth image registered to `camera`'s grid.
cv::Mat backProjectDepth(const cv::Mat& depth, const PinholeCamera& camera) {
  cv::Mat points(depth.size(), CV_32FC3, cv::Scalar::all(std::nanf("")));
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      if (!isValidDepth(d)) continue;
      const Eigen::Vector3d p = camera.backProject({x, y}, d);
      points.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                             static_cast<float>(p.z()));
    }
  return points;
}

// Views of a mop dataset as ObjectViews: the colour sensor's image and mask, and the depth of
// a depth sensor registered to it (same resolution and camera) back-projected to points.
class DatasetViewSource : public features::ViewSource {
 public:
  explicit DatasetViewSource(const std::string& dir) : reader_(dir), keys_(reader_.views()) {
    const auto& info = reader_.info();
    for (const auto& [name, s] : info.sensors) {
      if (s.kind == io::SensorKind::kColor && color_.empty()) color_ = name;
    }
    if (!info.fusion_color.empty()) color_ = info.fusion_color;
    if (color_.empty()) throw IoError(dir, "dataset has no colour sensor");
    const auto& cam = info.sensors.at(color_).camera;
    for (const auto& [name, s] : info.sensors)
      if (s.kind == io::SensorKind::kDepth && s.camera.width() == cam.width() &&
          s.camera.height() == cam.height() && s.camera.intrinsics() == cam.intrinsics() &&
          s.camera.T_camera_in_world().isApprox(cam.T_camera_in_world(), 1e-9))
        depth_ = name;
    if (depth_.empty() && !info.fusion_depth.empty()) {
      // A separate ToF camera: fuse it into the colour camera (sec. 2.3.1, Eq. 1-2).
      fusion_ = std::make_shared<fusion::TofToColorRegistration>(info.fusionCalibration());
      depth_ = info.fusion_depth;
    }
  }
  std::size_t size() const override { return keys_.size(); }
  features::ViewFeatures id(std::size_t i) const override {
    features::ViewFeatures v;
    v.category = keys_[i].category;
    v.instance = keys_[i].instance;
    v.index = keys_[i].index;
    return v;
  }
  features::ObjectView load(std::size_t i) const override {
    const io::ViewRecord r = reader_.readView(keys_[i]);
    features::ObjectView v;
    v.seed = stableHash(keys_[i].str());
    if (fusion_) {
      if (!r.depth.count(depth_) || !r.color.count(color_))
        throw DataError(keys_[i].str() + ": no '" + depth_ + "' depth or '" + color_ +
                        "' colour image");
      const fusion::FusedView f = fusion_->fuse(r.color.at(color_), r.depth.at(depth_));
      v.color = f.color;
      v.points = f.points;
      v.camera = f.camera;
      // The object mask on the fused grid: the colour mask where each fused pixel lands.
      v.mask = f.valid.clone();
      if (r.mask.count(color_)) {
        const cv::Mat& m = r.mask.at(color_);
        for (int y = 0; y < v.mask.rows; ++y)
          for (int x = 0; x < v.mask.cols; ++x) {
            if (!v.mask.at<std::uint8_t>(y, x)) continue;
            const cv::Vec2f u = f.color_coords.at<cv::Vec2f>(y, x);
            const int ux = static_cast<int>(std::lround(u[0])),
                      uy = static_cast<int>(std::lround(u[1]));
            const bool in =
                ux >= 0 && uy >= 0 && ux < m.cols && uy < m.rows && m.at<std::uint8_t>(uy, ux);
            if (!in) v.mask.at<std::uint8_t>(y, x) = 0;
          }
      }
      return v;
    }
    v.color = r.color.at(color_);
    if (r.mask.count(color_)) v.mask = r.mask.at(color_);
    v.camera = r.camera(reader_.info(), color_);
    if (!depth_.empty() && r.depth.count(depth_))
      v.points = backProjectDepth(r.depth.at(depth_), v.camera);
    else
      v.points = cv::Mat(v.color.size(), CV_32FC3, cv::Scalar::all(std::nanf("")));
    return v;
  }

 private:
  io::DatasetReader reader_;
  std::vector<io::ViewKey> keys_;
  std::string color_, depth_;
  std::shared_ptr<fusion::TofToColorRegistration> fusion_;  // set for ToF + colour rigs
};

// The turntable views of a Washington RGB-D Object Dataset folder (Lai et al. 2011; sec. 2.6.1
// ran the same protocol on it): per object, equally spaced masked frames of one recording, each
// the colour crop, its mask and the registered Kinect depth back-projected with the crop's camera.
class WashingtonViewSource : public features::ViewSource {
 public:
  WashingtonViewSource(const std::string& dir, const DatasetViewOptions& o)
      : ds_(dir), views_(ds_.turntableViews(o.washington_views, o.washington_video)) {
    if (views_.empty())
      throw IoError(dir, o.washington_video > 0
                             ? "no frame of recording " + std::to_string(o.washington_video) +
                                   " has a maskcrop.png (--washington-video)"
                             : std::string("no frame has a maskcrop.png"));
  }
  std::size_t size() const override { return views_.size(); }
  features::ViewFeatures id(std::size_t i) const override {
    features::ViewFeatures v;
    v.category = views_[i].key.category;
    v.instance = views_[i].key.instance;
    v.index = views_[i].index;
    return v;
  }
  features::ObjectView load(std::size_t i) const override {
    const RgbdFrame f = ds_.readFrame(views_[i].key);
    features::ObjectView v;
    v.seed = stableHash(views_[i].key.stem());
    v.color = f.color;
    v.mask = f.mask;
    v.camera = f.camera;
    v.points = backProjectDepth(f.depth, f.camera);
    return v;
  }

 private:
  io::WashingtonDataset ds_;
  std::vector<io::WashingtonView> views_;
};

// The selected descriptors with the options of `--descriptor-options FILE` ({"<descriptor>":
// {options}, ...}; empty path = defaults). Every problem is an IoError naming FILE, raised
// before any view is read: unknown or unselected descriptor, not an object, invalid fields.
std::vector<features::DescriptorInstance> createDescriptors(
    const features::DescriptorRegistry& registry, const std::vector<std::string>& names,
    const std::string& options_path) {
  Json options = Json::object();
  if (!options_path.empty()) {
    options = readJsonFile(options_path);
    if (!options.is_object())
      throw IoError(options_path, "expected a JSON object {\"<descriptor>\": {options}, ...}");
    for (const auto& [name, o] : options.items()) {
      if (!registry.contains(name))
        throw IoError(options_path, "unknown descriptor '" + name + "'");
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw IoError(options_path,
                      "options for '" + name + "', which is not among the selected descriptors");
      if (!o.is_object())
        throw IoError(options_path, "'" + name + "': expected an object of option fields");
    }
  }
  std::vector<features::DescriptorInstance> selected;
  for (const auto& n : names) {
    if (!options.contains(n)) {
      selected.push_back(registry.create(n));
      continue;
    }
    try {
      selected.push_back(registry.create(n, options.at(n)));
    } catch (const InvalidArgument& e) {
      throw IoError(options_path, "'" + n + "': " + e.what());
    }
  }
  return selected;
}

}  // namespace

void addDatasetViewOptions(CLI::App* cmd, DatasetViewOptions& o) {
  cmd->add_option("--washington-views", o.washington_views,
                  "Washington RGB-D folder: views per object, equally spaced masked frames of one "
                  "recording (default 36, as the dissertation's turntable)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--washington-video", o.washington_video,
                  "Washington RGB-D folder: the recording to take the views from (1, 2, 4; default "
                  "0 = each object's lowest)")
      ->check(CLI::Range(0, 1000));
}

std::vector<std::string> datasetViewArgs(const DatasetViewOptions& o) {
  return {"--washington-views", std::to_string(o.washington_views), "--washington-video",
          std::to_string(o.washington_video)};
}

bool isWashingtonDataset(const std::string& dir) {
  std::error_code ec;
  return !std::filesystem::exists(std::filesystem::path(dir) / "dataset.json", ec) &&
         io::WashingtonDataset::looksLike(dir);
}

std::unique_ptr<features::ViewSource> datasetViewSource(const std::string& dir,
                                                        const DatasetViewOptions& o) {
  if (isWashingtonDataset(dir)) return std::make_unique<WashingtonViewSource>(dir, o);
  return std::make_unique<DatasetViewSource>(dir);
}

std::string datasetId(const std::string& dir, const DatasetViewOptions& o) {
  std::string id = std::filesystem::absolute(dir).lexically_normal().string();
  if (isWashingtonDataset(dir))
    id += " (washington: " + std::to_string(o.washington_views) + " views of recording " +
          (o.washington_video > 0 ? std::to_string(o.washington_video) : std::string("lowest")) +
          ")";
  return id;
}

void requireFeaturesOf(const std::string& file, const std::string& dataset_id,
                       const std::string& hint, const std::string& options_path) {
  const features::FeatureFileHeader h = features::FeatureFile::readHeader(file);
  if (h.dataset != dataset_id)
    throw IoError(file,
                  "was computed from '" + h.dataset + "', not from '" + dataset_id + "'; " + hint);
  if (options_path.empty()) return;
  const Json options = readJsonFile(options_path);
  if (!options.is_object())
    throw IoError(options_path, "expected a JSON object {\"<descriptor>\": {options}, ...}");
  for (const auto& [name, fields] : options.items()) {
    const int c = h.column(name);
    if (c < 0)
      throw IoError(file,
                    "has no descriptor '" + name + "' (set in " + options_path + "); " + hint);
    if (!fields.is_object())
      throw IoError(options_path, "'" + name + "': expected an object of option fields");
    const Json& have = h.columns[static_cast<std::size_t>(c)].options;
    for (const auto& [field, value] : fields.items())
      if (!have.contains(field) || have.at(field) != value)
        throw IoError(file,
                      "descriptor '" + name + "' has " + field + " = " +
                          (have.contains(field) ? have.at(field).dump() : std::string("(none)")) +
                          ", " + options_path + " asks for " + value.dump() + "; " + hint);
  }
}

void registerFeaturesCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "features");
  struct Args {
    std::string dataset, out, descriptors, descriptor_options;
    DatasetViewOptions views;
    int threads = 0;
    bool list = false, json = false, no_resume = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("DATASET", a->dataset,
                  "mop dataset directory or Washington RGB-D Object Dataset folder");
  cmd->add_option("--out", a->out, "feature file to write (docs/formats.md, 'mop feature file')");
  cmd->add_option("--descriptors", a->descriptors,
                  "comma-separated descriptor names (default: all registered)");
  cmd->add_option(
      "--descriptor-options", a->descriptor_options,
      "JSON file {\"<descriptor>\": {<field>: value, ...}, ...}: options other than the "
      "defaults (fields as in --list --json); the feature file records them");
  cmd->add_option("--threads", a->threads, "worker threads (0 = one per core)")
      ->check(CLI::Range(0, 256));
  addDatasetViewOptions(cmd, a->views);
  cmd->add_flag("--no-resume", a->no_resume, "ignore an unfinished FILE.partial and start over");
  cmd->add_flag("--list", a->list, "list the descriptors instead of computing them");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a, &g]() {
    const auto registry = features::builtinRegistry();
    if (a->list) {
      Json list = Json::array();
      for (const auto& name : registry.names()) {
        const auto d = registry.create(name);
        list.push_back({{"name", name},
                        {"modality", features::toString(d.modality)},
                        {"dim", d.dim()},
                        {"bow", d.isBagOfWords()},
                        {"options", d.options}});
      }
      if (a->json) {
        printJson({{"descriptors", list}});
      } else {
        for (const auto& d : list)
          std::cout << d["name"].get<std::string>() << "  " << d["modality"].get<std::string>()
                    << "  dim " << d["dim"]
                    << (d["bow"].get<bool>() ? "  (local, bag of words)" : "") << "\n";
      }
      return;
    }
    if (a->dataset.empty()) throw UsageError("features: DATASET is required (or --list)");
    if (a->out.empty()) throw UsageError("features: --out FILE is required");
    std::vector<std::string> names =
        a->descriptors.empty() ? registry.names() : splitList(a->descriptors);
    const std::vector<features::DescriptorInstance> selected =
        createDescriptors(registry, names, a->descriptor_options);
    const auto source = datasetViewSource(a->dataset, a->views);
    features::ExtractionOptions eo;
    eo.threads = a->threads;
    eo.resume = !a->no_resume;
    const auto r = features::extractFeatures(*source, selected, datasetId(a->dataset, a->views),
                                             a->out, eo, g.progress());
    if (a->json) {
      printJson({{"out", a->out},
                 {"views", r.views},
                 {"computed", r.computed},
                 {"resumed", r.resumed},
                 {"descriptors", names}});
    } else if (!g.quiet) {
      std::cerr << "features: " << r.views << " views (" << r.computed << " computed, " << r.resumed
                << " resumed) -> " << a->out << "\n";
    }
  });
}

}  // namespace mop::cli
