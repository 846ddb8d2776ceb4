#include "mop/sim/inhand_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/geometry.hpp"
#include "mop/io/dataset.hpp"
#include "mop/io/image.hpp"
#include "mop/sim/icub_kinematics.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/inhand_presets.hpp"

namespace mop::sim {

void ViewBand::validate() const {
  requireField(theta_min_deg >= 0 && theta_max_deg <= 180 && theta_min_deg < theta_max_deg,
               "ViewBand.theta_min_deg/theta_max_deg",
               std::to_string(theta_min_deg) + "," + std::to_string(theta_max_deg),
               "need 0 <= min < max <= 180");
  requireField(phi_min_deg >= 0 && phi_max_deg <= 360 && phi_min_deg < phi_max_deg,
               "ViewBand.phi_min_deg/phi_max_deg",
               std::to_string(phi_min_deg) + "," + std::to_string(phi_max_deg),
               "need 0 <= min < max <= 360");
}

Viewpoint sampleViewpoint(Rng& rng, const ViewBand& band) {
  return sampleViewBand(rng, band.theta_min_deg * kRadPerDeg, band.theta_max_deg * kRadPerDeg,
                        band.phi_min_deg * kRadPerDeg, band.phi_max_deg * kRadPerDeg);
}

void InHandDatasetOptions::validate() const {
  requireField(viewpoints >= 1 && viewpoints <= 10000, "InHandDatasetOptions.viewpoints",
               viewpoints, "must be in 1..10000");
  band.validate();
  requireField(table_samples >= 1, "InHandDatasetOptions.table_samples", table_samples,
               "must be >= 1");
  rig.validate();
}

Json InHandDatasetSummary::toJson() const {
  Json j = {{"set", set},
            {"out", out},
            {"objects", objects},
            {"views_written", views_written},
            {"views_skipped", views_skipped},
            {"triangles", triangles}};
  if (viewpoints_solved) {
    j["viewpoint_error_mean_deg"] = viewpoint_error_mean_deg;
    j["viewpoint_error_max_deg"] = viewpoint_error_max_deg;
  }
  return j;
}

std::vector<Eigen::VectorXd> readJointConfigurations(const std::string& path, std::size_t n) {
  const Json j = readJsonFile(path);
  if (j.is_object() && !j.contains("joints_deg")) throw IoError(path, "missing field 'joints_deg'");
  const Json& list = j.is_object() ? j.at("joints_deg") : j;
  if (!list.is_array() || list.empty())
    throw IoError(path, "expected a non-empty list of joint vectors [deg]");
  std::vector<Eigen::VectorXd> qs;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Json& row = list[i];
    if (!row.is_array() || row.size() != n)
      throw IoError(path, "joint vector " + std::to_string(i) + ": expected " + std::to_string(n) +
                              " numbers [deg]");
    Eigen::VectorXd q(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) {
      if (!row[k].is_number())
        throw IoError(path, "joint vector " + std::to_string(i) + ": entries must be numbers");
      q[static_cast<Eigen::Index>(k)] = row[k].get<double>() * kRadPerDeg;
    }
    qs.push_back(q);
  }
  return qs;
}

std::string graspInstanceName(const Eigen::Vector3d& g) {
  std::ostringstream s;
  s << "grasp_x" << std::lround(g[0]) << "_y" << std::lround(g[1]) << "_z" << std::lround(g[2]);
  return s.str();
}

namespace {

// The dataset description: sensors of the rig, one category per distinct category of the
// objects; objects that share a category (two cups of one kind) become instances of it named
// after the object. `instances` receives each object's instance name.
io::DatasetInfo inHandDatasetInfo(const ObjectSet& set, const Json& spec,
                                  const std::vector<const ObjectEntry*>& objects,
                                  const InHandDatasetOptions& o, const DhChain& arm,
                                  std::vector<std::string>& instances) {
  io::DatasetInfo info;
  info.name = set.name;
  info.rig = "inhand";
  const Intrinsics k = o.rig.geometry.intrinsics;
  const bool stereo = o.rig.render_second_eye;
  info.sensors["left"] = {io::SensorKind::kColor, PinholeCamera(k), 1e-4};
  if (stereo) info.sensors["right"] = {io::SensorKind::kColor, PinholeCamera(k), 1e-4};
  info.sensors["left_depth"] = {io::SensorKind::kDepth, PinholeCamera(k), 1e-4};
  const Eigen::Vector3d& g = o.rig.geometry.grasp_rotation_deg;
  info.extra = {{"generator", "mop synth inhand"},
                {"seed", o.seed},
                {"object_set", set.spec.is_null() ? spec : set.spec},
                {"grasp_rotation_deg", std::vector<double>{g[0], g[1], g[2]}},
                {"encoder_noise_deg", o.rig.encoder_noise_deg},
                {"joint_names", arm.jointNames()},
                {"baseline_m", o.rig.geometry.baseline_m},
                {"main_eye", "left"}};
  const std::string grasp_inst = graspInstanceName(g);
  std::map<std::string, int> per_category;
  for (const auto* obj : objects) ++per_category[obj->category];
  instances.clear();
  for (const auto* obj : objects) {
    instances.push_back(per_category[obj->category] > 1 ? obj->name + "-" + grasp_inst
                                                        : grasp_inst);
    auto it = std::find_if(info.categories.begin(), info.categories.end(),
                           [&](const io::CategorySpec& c) { return c.name == obj->category; });
    if (it == info.categories.end())
      info.categories.push_back({obj->category, {{instances.back(), Json::object()}}});
    else
      it->instances.push_back({instances.back(), Json::object()});
  }
  return info;
}

// One rendered view as a dataset record.
io::ViewRecord viewRecord(const io::ViewKey& key, const InHandView& v, const DhChain& arm,
                          bool stereo) {
  io::ViewRecord rec;
  rec.key = key;
  rec.color["left"] = v.color;
  if (stereo) rec.color["right"] = v.second_color;
  rec.depth["left_depth"] = v.depth;
  rec.mask["left"] = v.mask;
  rec.T_object_in_world = v.T_model_in_root;
  rec.T_camera_in_world["left"] = v.state.main_camera.T_camera_in_world();
  rec.T_camera_in_world["left_depth"] = v.state.main_camera.T_camera_in_world();
  if (stereo) rec.T_camera_in_world["right"] = v.state.second_camera.T_camera_in_world();
  rec.joint_positions.assign(v.q_reported.data(), v.q_reported.data() + v.q_reported.size());
  rec.extra = v.extraJson(arm);
  return rec;
}

}  // namespace

InHandDatasetSummary writeInHandDataset(const ObjectSet& set, const Json& spec,
                                        const std::string& out_dir, const InHandDatasetOptions& o,
                                        const ProgressOptions& progress_options) {
  // Everything is checked before the first file is written.
  o.validate();
  std::vector<const ObjectEntry*> objects;
  if (o.objects.empty()) {
    for (const auto& obj : set.objects) objects.push_back(&obj);
  } else {
    for (const auto& n : o.objects) objects.push_back(&set.find(n));
  }
  const DhChain arm = icubTorsoRightArm();
  for (const auto& q : o.joints) arm.checkLimits(q);  // the size, then each joint's limits
  InHandRig rig(o.rig);  // UnavailableError without EGL, before any output

  // Target viewpoints: area-uniform on the band, the same for every object.
  std::vector<Viewpoint> targets;
  if (o.joints.empty()) {
    Rng rng(deriveSeed(o.seed, 0x71e3));
    for (int i = 0; i < o.viewpoints; ++i) targets.push_back(sampleViewpoint(rng, o.band));
  }
  const std::size_t per_object = o.joints.empty() ? targets.size() : o.joints.size();
  const bool stereo = o.rig.render_second_eye;

  std::vector<std::string> inst_of;
  const io::DatasetInfo info = inHandDatasetInfo(set, spec, objects, o, arm, inst_of);
  io::DatasetWriter writer(out_dir, info);

  InHandDatasetSummary s;
  s.set = set.name;
  s.out = out_dir;
  s.objects = objects.size();
  Progress progress("synth inhand", objects.size() * per_object, progress_options);
  double err_sum = 0;
  for (std::size_t oi = 0; oi < objects.size(); ++oi) {
    const ObjectEntry& obj = *objects[oi];
    rig.setObject(obj.model);
    const std::string& inst = inst_of[oi];
    writer.declareInstance(obj.category,
                           {inst, {{"object", obj.name}, {"object_offset_m", rig.objectOffset()}}});
    std::unique_ptr<ViewpointJointTable> table;
    for (std::size_t vi = 0; vi < per_object; ++vi) {
      io::ViewKey key{obj.category, inst, static_cast<int>(vi)};
      if (writer.hasView(key)) {
        ++s.views_skipped;
        progress.advance();
        continue;
      }
      Eigen::VectorXd q;
      Json target = nullptr;
      if (!o.joints.empty()) {
        q = o.joints[vi];
      } else {
        if (!table) {
          ViewpointTableOptions to;
          to.samples = o.table_samples;
          to.seed = deriveSeed(o.seed, 0x7ab);
          table = std::make_unique<ViewpointJointTable>(rig.geometry(), to);
        }
        const JointSolution sol = table->solve(targets[vi]);
        q = sol.q;
        err_sum += sol.error_deg;
        s.viewpoint_error_max_deg = std::max(s.viewpoint_error_max_deg, sol.error_deg);
        ++s.viewpoints_solved;
        target = {{"theta_deg", targets[vi].thetaDeg()},
                  {"phi_deg", targets[vi].phiDeg()},
                  {"error_deg", sol.error_deg}};
      }
      const InHandView v = rig.render(q, deriveSeed(o.seed, oi * 100000 + vi));
      io::ViewRecord rec = viewRecord(key, v, arm, stereo);
      rec.extra["object"] = obj.name;
      if (!target.is_null()) rec.extra["target_viewpoint"] = target;
      writer.writeView(rec);
      ++s.views_written;
      progress.advance();
    }
  }
  progress.finish();
  if (s.viewpoints_solved)
    s.viewpoint_error_mean_deg = err_sum / static_cast<double>(s.viewpoints_solved);
  s.triangles = rig.triangleCount();
  return s;
}

void checkContactSheetPath(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    throw IoError(path, "contact sheet must be .png or .jpg");
}

void writeInHandContactSheet(const std::string& dataset_dir, const std::string& path) {
  // Format from the extension (.png, .jpg), checked before the dataset is read.
  checkContactSheetPath(path);
  const io::DatasetReader reader(dataset_dir);
  std::map<std::string, std::vector<cv::Mat>> strips;
  std::vector<std::string> order;
  constexpr std::size_t kShown = 6;  // views per category on the sheet
  for (const io::ViewKey& key : reader.views()) {
    if (strips.count(key.category) && strips[key.category].size() >= kShown) continue;
    const io::ViewRecord v = reader.readView(key);
    auto it = v.color.find("left");
    if (it == v.color.end()) continue;
    cv::Mat t;
    cv::resize(it->second, t, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
    if (!strips.count(key.category)) order.push_back(key.category);
    strips[key.category].push_back(t);
  }
  if (order.empty()) throw DataError(dataset_dir + ": no views for a contact sheet");
  std::size_t per = 0;
  for (const auto& [n, strip] : strips) per = std::max(per, strip.size());
  per = std::min(per, kShown);
  const int strip_w = static_cast<int>(per) * 160, strip_h = 120 + 18;
  const int cols = order.size() > 8 ? 2 : 1;
  const int rows = static_cast<int>((order.size() + cols - 1) / cols);
  cv::Mat sheet(rows * strip_h, cols * (strip_w + 8), CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int x0 = static_cast<int>(i % cols) * (strip_w + 8),
              y0 = static_cast<int>(i / cols) * strip_h;
    cv::putText(sheet, order[i], cv::Point(x0 + 4, y0 + 13), cv::FONT_HERSHEY_SIMPLEX, 0.42,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    const auto& strip = strips[order[i]];
    for (std::size_t k = 0; k < strip.size() && k < per; ++k)
      strip[k].copyTo(sheet(cv::Rect(x0 + static_cast<int>(k) * 160, y0 + 18, 160, 120)));
  }
  io::writeImageAtomic(path, sheet, std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 88});
}

InHandRunResult runInHand(const InHandRun& run, const ProgressOptions& progress) {
  InHandRunResult result;
  if (run.reachability > 0) {
    InHandGeometryOptions go;
    go.grasp_rotation_deg = run.grasp_deg;
    result.reachability =
        measureReachability(InHandGeometry(go), run.reachability, run.options.seed);
    if (run.out.empty() && run.dump_set.empty()) return result;
  }
  if (run.set.empty()) throw InvalidArgument("synth inhand: --set NAME is required");
  if (run.out.empty() && run.dump_set.empty())
    throw InvalidArgument("synth inhand: --out DIR is required (or --dump-set FILE)");
  const ObjectSet set = loadInHandSet(run.set);
  InHandDatasetOptions o = run.options;
  o.objects = options::splitList(run.objects);
  o.rig.geometry.grasp_rotation_deg = run.grasp_deg;
  o.rig.render_second_eye = run.stereo;
  if (!run.out.empty()) {
    o.validate();
    if (!run.contact_sheet.empty()) checkContactSheetPath(run.contact_sheet);
    if (!run.joints_file.empty())
      o.joints = readJointConfigurations(run.joints_file, icubTorsoRightArm().size());
  }
  if (!run.dump_set.empty()) writeObjectSet(run.dump_set, set.spec);
  if (run.out.empty()) {
    result.summary = {
        {"set", set.name}, {"dump_set", run.dump_set}, {"objects", set.objects.size()}};
    return result;
  }
  result.summary = writeInHandDataset(set, set.spec, run.out, o, progress).toJson();
  if (!run.contact_sheet.empty()) writeInHandContactSheet(run.out, run.contact_sheet);
  return result;
}

}  // namespace mop::sim
