// mop features DATASET --out FILE: every descriptor of sec. 2.4 for every view of a mop dataset.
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
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/fusion/tof_to_color.hpp"
#include "mop/io/dataset.hpp"

namespace mop::cli {

namespace {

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
          s.camera.height() == cam.height() &&
          s.camera.intrinsics() == cam.intrinsics() &&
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
    v.seed = std::hash<std::string>{}(keys_[i].str());
    if (fusion_) {
      if (!r.depth.count(depth_) || !r.color.count(color_))
        throw DataError(keys_[i].str() + ": no '" + depth_ + "' depth or '" + color_ + "' colour image");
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
            const int ux = static_cast<int>(std::lround(u[0])), uy = static_cast<int>(std::lround(u[1]));
            const bool in = ux >= 0 && uy >= 0 && ux < m.cols && uy < m.rows && m.at<std::uint8_t>(uy, ux);
            if (!in) v.mask.at<std::uint8_t>(y, x) = 0;
          }
      }
      return v;
    }
    v.color = r.color.at(color_);
    if (r.mask.count(color_)) v.mask = r.mask.at(color_);
    v.camera = r.camera(reader_.info(), color_);
    v.points = cv::Mat(v.color.size(), CV_32FC3, cv::Scalar::all(std::nanf("")));
    if (!depth_.empty() && r.depth.count(depth_)) {
      const cv::Mat& z = r.depth.at(depth_);
      for (int y = 0; y < z.rows; ++y)
        for (int x = 0; x < z.cols; ++x) {
          const float d = z.at<float>(y, x);
          if (!isValidDepth(d)) continue;
          const Eigen::Vector3d p = v.camera.backProject({x, y}, d);
          v.points.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                   static_cast<float>(p.z()));
        }
    }
    return v;
  }

 private:
  io::DatasetReader reader_;
  std::vector<io::ViewKey> keys_;
  std::string color_, depth_;
  std::shared_ptr<fusion::TofToColorRegistration> fusion_;  // set for ToF + colour rigs
};

// The selected descriptors with the options of `--descriptor-options FILE` ({"<descriptor>":
// {options}, ...}; empty path = defaults). Every problem is an IoError naming FILE, raised
// before any view is read: unknown or unselected descriptor, not an object, invalid fields.
std::vector<features::DescriptorInstance> createDescriptors(const features::DescriptorRegistry& registry,
                                                            const std::vector<std::string>& names,
                                                            const std::string& options_path) {
  Json options = Json::object();
  if (!options_path.empty()) {
    options = readJsonFile(options_path);
    if (!options.is_object())
      throw IoError(options_path, "expected a JSON object {\"<descriptor>\": {options}, ...}");
    for (const auto& [name, o] : options.items()) {
      if (!registry.contains(name)) throw IoError(options_path, "unknown descriptor '" + name + "'");
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw IoError(options_path, "options for '" + name + "', which is not among the selected descriptors");
      if (!o.is_object()) throw IoError(options_path, "'" + name + "': expected an object of option fields");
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

std::unique_ptr<features::ViewSource> datasetViewSource(const std::string& dir) {
  return std::make_unique<DatasetViewSource>(dir);
}

void registerFeaturesCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = app.add_subcommand(
      "features", "compute the descriptors of sec. 2.4 for every view of a dataset, or list them");
  struct Args {
    std::string dataset, out, descriptors, descriptor_options;
    int threads = 0;
    bool list = false, json = false, no_resume = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("DATASET", a->dataset, "mop dataset directory");
  cmd->add_option("--out", a->out, "feature file to write (docs/formats.md, 'mop feature file')");
  cmd->add_option("--descriptors", a->descriptors,
                  "comma-separated descriptor names (default: all registered)");
  cmd->add_option("--descriptor-options", a->descriptor_options,
                  "JSON file {\"<descriptor>\": {<field>: value, ...}, ...}: options other than the "
                  "defaults (fields as in --list --json); the feature file records them");
  cmd->add_option("--threads", a->threads, "worker threads (0 = one per core)")->check(CLI::Range(0, 256));
  cmd->add_flag("--no-resume", a->no_resume, "ignore an unfinished FILE.partial and start over");
  cmd->add_flag("--list", a->list, "list the descriptors instead of computing them");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a, &g]() {
    const auto registry = features::builtinRegistry();
    if (a->list) {
      Json list = Json::array();
      for (const auto& name : registry.names()) {
        const auto d = registry.create(name);
        list.push_back({{"name", name}, {"modality", features::toString(d.modality)},
                        {"dim", d.dim()}, {"bow", d.isBagOfWords()}, {"options", d.options}});
      }
      if (a->json) {
        printJson({{"descriptors", list}});
      } else {
        for (const auto& d : list)
          std::cout << d["name"].get<std::string>() << "  " << d["modality"].get<std::string>()
                    << "  dim " << d["dim"] << (d["bow"].get<bool>() ? "  (local, bag of words)" : "")
                    << "\n";
      }
      return;
    }
    if (a->dataset.empty()) throw UsageError("features: DATASET is required (or --list)");
    if (a->out.empty()) throw UsageError("features: --out FILE is required");
    std::vector<std::string> names = a->descriptors.empty() ? registry.names() : splitList(a->descriptors);
    const std::vector<features::DescriptorInstance> selected =
        createDescriptors(registry, names, a->descriptor_options);
    const DatasetViewSource source(a->dataset);
    features::ExtractionOptions eo;
    eo.threads = a->threads;
    eo.resume = !a->no_resume;
    const std::string dataset_id = std::filesystem::absolute(a->dataset).lexically_normal().string();
    const auto r = features::extractFeatures(source, selected, dataset_id, a->out, eo, g.progress());
    if (a->json) {
      printJson({{"out", a->out}, {"views", r.views}, {"computed", r.computed}, {"resumed", r.resumed},
                 {"descriptors", names}});
    } else if (!g.quiet) {
      std::cerr << "features: " << r.views << " views (" << r.computed << " computed, " << r.resumed
                << " resumed) -> " << a->out << "\n";
    }
  });
}

}  // namespace mop::cli
