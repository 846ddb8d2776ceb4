// The describers of describe.hpp that read images or a dataset's index (not linked by the `mop`
// front).

#include <map>
#include <opencv2/core.hpp>

#include "mop/io/dataset.hpp"
#include "mop/io/describe.hpp"
#include "mop/io/kinect.hpp"

namespace mop::io {

Json describeKinectFrame(const std::string& path) {
  const KinectFramePaths p = kinectFramePaths(path);
  const RgbdFrame f = readKinectFrame(path);
  const KinectIntrinsics k = readKinectIntrinsics(p.xml);
  double zmin = 0, zmax = 0;
  cv::Mat valid = f.depth > 0;
  if (cv::countNonZero(valid) > 0) cv::minMaxLoc(f.depth, &zmin, &zmax, nullptr, nullptr, valid);
  const Intrinsics& in = f.camera.intrinsics();
  return {{"kind", "rgbd_frame"},
          {"path", path},
          {"depth_file", p.depth},
          {"color_file", p.rgb},
          {"intrinsics_file", p.xml},
          {"width", f.width()},
          {"height", f.height()},
          {"valid_depth", f.validDepthCount()},
          {"depth_min_m", zmin},
          {"depth_max_m", zmax},
          {"depth_factor", k.depth_factor},
          {"fx", in.fx},
          {"fy", in.fy},
          {"cx", in.cx},
          {"cy", in.cy}};
}

Json describeMopDataset(const std::string& path) {
  const DatasetReader r(path);
  const DatasetInfo& info = r.info();
  const auto views = r.views();
  std::map<std::string, std::size_t> per_cat;
  for (const auto& v : views) ++per_cat[v.category];
  Json cats = Json::array(), per = Json::object();
  for (const auto& c : info.categories) {
    cats.push_back(c.name);
    per[c.name] = {{"instances", c.instances.size()}, {"views", per_cat[c.name]}};
  }
  Json sensors = Json::object();
  for (const auto& [n, s] : info.sensors)
    sensors[n] = {
        {"kind", toString(s.kind)}, {"width", s.camera.width()}, {"height", s.camera.height()}};
  Json j = {{"kind", "mop_dataset"},
            {"path", r.directory()},
            {"version", kDatasetFormatVersion},
            {"name", info.name},
            {"rig", info.rig},
            {"categories", cats},
            {"per_category", per},
            {"instances", info.instanceCount()},
            {"views", views.size()},
            {"sensors", sensors}};
  if (!info.fusion_color.empty())
    j["fusion"] = {{"color", info.fusion_color}, {"depth", info.fusion_depth}};
  return j;
}

}  // namespace mop::io
