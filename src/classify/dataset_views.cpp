#include "mop/classify/dataset_views.hpp"

#include <cmath>
#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/rgbd_frame.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/feature_file.hpp"
#include "mop/features/registry.hpp"
#include "mop/fusion/tof_to_color.hpp"
#include "mop/io/dataset.hpp"
#include "mop/io/washington.hpp"

namespace mop::classify {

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

}  // namespace

bool isWashingtonDataset(const std::string& dir) {
  std::error_code ec;
  return !std::filesystem::exists(std::filesystem::path(dir) / "dataset.json", ec) &&
         io::WashingtonDataset::looksLike(dir);
}

std::unique_ptr<features::ViewSource> datasetViews(const std::string& dir,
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

features::ExtractionResult extractDatasetFeatures(const std::string& dataset,
                                                  const DatasetViewOptions& views,
                                                  const std::vector<std::string>& descriptors,
                                                  const std::string& descriptor_options,
                                                  const std::string& out,
                                                  const features::ExtractionOptions& options,
                                                  const ProgressOptions& progress) {
  const features::DescriptorRegistry registry = features::builtinRegistry();
  const std::vector<features::DescriptorInstance> selected = features::createDescriptors(
      registry, descriptors.empty() ? registry.names() : descriptors, descriptor_options);
  const auto source = datasetViews(dataset, views);
  return features::extractFeatures(*source, selected, datasetId(dataset, views), out, options,
                                   progress);
}

void reuseOrExtractFeatures(const std::string& dataset, const DatasetViewOptions& views,
                            const std::string& descriptor_options, const std::string& file,
                            const std::string& hint, const ProgressOptions& progress) {
  if (std::filesystem::exists(file))
    features::requireFeaturesOf(file, datasetId(dataset, views), hint, descriptor_options);
  else
    extractDatasetFeatures(dataset, views, {}, descriptor_options, file, {}, progress);
}

FeatureTable featuresOfInput(const std::string& input, const std::string& cache,
                             const ProgressOptions& progress) {
  std::error_code ec;
  if (!std::filesystem::is_directory(input, ec)) return loadFeatureTable(input);
  reuseOrExtractFeatures(input, {}, "", cache,
                         "remove it to extract the features of the new dataset", progress);
  return loadFeatureTable(cache);
}

}  // namespace mop::classify
