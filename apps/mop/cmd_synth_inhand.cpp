// mop synth inhand --set NAME [--viewpoints N] [--seed S] --out DIR: renders the in-hand rig
// (sec. 3.1, 3.3.1) holding each object of a set at sampled viewpoints or given joint
// configurations and writes mop's dataset layout (docs/formats.md), one category per object.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "cli.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/progress.hpp"
#include "mop/core/rng.hpp"
#include "mop/io/dataset.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/inhand_rig.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::cli {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct SynthInhandArgs {
  std::string set;
  std::string objects;
  int viewpoints = 12;
  std::string joints_file;
  std::uint64_t seed = 1;
  std::vector<double> grasp{0.0, 0.0, 0.0};
  double encoder_noise_deg = 0.0;
  double pixel_noise = 2.5;
  bool no_stereo = false;
  std::size_t table_samples = 20000;
  double theta_min = 0, theta_max = 90, phi_min = 160, phi_max = 270;
  std::string out;
  std::string dump_set;
  std::string contact_sheet;
  std::size_t reachability = 0;
  bool json = false;
};

//! Joint vectors [rad] from a JSON file: {"joints_deg": [[10 numbers], …]} or a bare list.
std::vector<Eigen::VectorXd> readJoints(const std::string& path, std::size_t n) {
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
      q[static_cast<Eigen::Index>(k)] = row[k].get<double>() * kDeg;
    }
    qs.push_back(q);
  }
  return qs;
}

std::string instanceName(const std::vector<double>& g) {
  std::ostringstream s;
  s << "grasp_x" << std::lround(g[0]) << "_y" << std::lround(g[1]) << "_z" << std::lround(g[2]);
  return s.str();
}

//! A PNG mosaic of the left-eye views of the dataset: one strip of views per object, labelled.
void writeContactSheet(const std::string& dataset_dir, const std::string& path) {
  const io::DatasetReader reader(dataset_dir);
  std::map<std::string, std::vector<cv::Mat>> strips;
  std::vector<std::string> order;
  for (const io::ViewKey& key : reader.views()) {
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
  for (const auto& [n, s] : strips) per = std::max(per, s.size());
  per = std::min<std::size_t>(per, 6);
  const int strip_w = static_cast<int>(per) * 160, strip_h = 120 + 18;
  const int cols = order.size() > 8 ? 2 : 1;
  const int rows = static_cast<int>((order.size() + cols - 1) / cols);
  cv::Mat sheet(rows * strip_h, cols * (strip_w + 8), CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int x0 = static_cast<int>(i % cols) * (strip_w + 8),
              y0 = static_cast<int>(i / cols) * strip_h;
    cv::putText(sheet, order[i], cv::Point(x0 + 4, y0 + 13), cv::FONT_HERSHEY_SIMPLEX, 0.42,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    const auto& s = strips[order[i]];
    for (std::size_t k = 0; k < s.size() && k < per; ++k)
      s[k].copyTo(sheet(cv::Rect(x0 + static_cast<int>(k) * 160, y0 + 18, 160, 120)));
  }
  // Format from the extension (.png, .jpg); written under a temporary name and renamed.
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    throw IoError(path, "contact sheet must be .png or .jpg");
  writeFileAtomic(path, [&](const std::string& tmp) {
    const std::vector<int> params = {cv::IMWRITE_JPEG_QUALITY, 88};
    if (!cv::imwrite(tmp + ext, sheet, params))
      throw IoError(path, "could not write the contact sheet");
    std::filesystem::rename(tmp + ext, tmp);
  });
}

void runSynthInhand(const SynthInhandArgs& a, const GlobalOptions& g) {
  if (a.reachability > 0) {
    // The reachable part of the view sphere (sec. 3.6): uniform joint samples within the limits.
    sim::InHandGeometryOptions go;
    go.grasp_rotation_deg = Eigen::Vector3d(a.grasp.at(0), a.grasp.at(1), a.grasp.at(2));
    const sim::ReachabilityReport r =
        sim::measureReachability(sim::InHandGeometry(go), a.reachability, a.seed);
    Json j = r.toJson();
    if (!a.json) j.erase("counts");
    printJson(j);
    if (a.out.empty() && a.dump_set.empty()) return;
  }
  if (a.set.empty()) throw UsageError("synth inhand: --set NAME is required");
  // Everything is checked before the first file is written.
  const bool is_file = !sim::isInHandPreset(a.set) && std::filesystem::exists(a.set);
  if (!is_file && !sim::isInHandPreset(a.set))
    sim::inHandPresetJson(a.set);  // InvalidArgument naming the presets
  const Json spec = is_file ? readJsonFile(a.set) : sim::inHandPresetJson(a.set);
  const sim::ObjectSet set =
      is_file ? sim::loadObjectSet(a.set) : sim::objectSetFromJson(spec, "preset " + a.set);
  if (!a.dump_set.empty()) sim::writeObjectSet(a.dump_set, set.spec.is_null() ? spec : set.spec);
  if (a.out.empty()) {
    if (a.dump_set.empty())
      throw UsageError("synth inhand: --out DIR is required (or --dump-set FILE)");
    if (a.json)
      printJson({{"set", set.name}, {"dump_set", a.dump_set}, {"objects", set.objects.size()}});
    return;
  }
  std::vector<const sim::ObjectEntry*> objects;
  if (a.objects.empty()) {
    for (const auto& o : set.objects) objects.push_back(&o);
  } else {
    for (const auto& n : splitList(a.objects)) objects.push_back(&set.find(n));
  }
  requireField(a.grasp.size() == 3, "--grasp-rotation", a.grasp.size(),
               "expected three angles rx,ry,rz [deg]");
  requireField(a.viewpoints >= 1 && a.viewpoints <= 10000, "--viewpoints", a.viewpoints,
               "must be in 1..10000");
  requireField(a.theta_min >= 0 && a.theta_max <= 180 && a.theta_min < a.theta_max,
               "--theta-min/--theta-max",
               std::to_string(a.theta_min) + "," + std::to_string(a.theta_max),
               "need 0 <= min < max <= 180");
  requireField(a.phi_min >= 0 && a.phi_max <= 360 && a.phi_min < a.phi_max, "--phi-min/--phi-max",
               std::to_string(a.phi_min) + "," + std::to_string(a.phi_max),
               "need 0 <= min < max <= 360");

  sim::InHandRigOptions ro;
  ro.geometry.grasp_rotation_deg = Eigen::Vector3d(a.grasp[0], a.grasp[1], a.grasp[2]);
  ro.encoder_noise_deg = a.encoder_noise_deg;
  ro.pixel_noise_sigma = a.pixel_noise;
  ro.render_second_eye = !a.no_stereo;
  ro.validate();
  const sim::DhChain arm = sim::icubTorsoRightArm();
  std::vector<Eigen::VectorXd> given;
  if (!a.joints_file.empty()) {
    given = readJoints(a.joints_file, arm.size());
    for (const auto& q : given) arm.checkLimits(q);  // names the joint outside its limits
  }
  sim::InHandRig rig(ro);  // UnavailableError without EGL, before any output

  // Target viewpoints: area-uniform on the band (cos θ uniform), the same for every object.
  std::vector<sim::Viewpoint> targets;
  if (given.empty()) {
    Rng rng(deriveSeed(a.seed, 0x71e3));
    const double c0 = std::cos(a.theta_max * kDeg), c1 = std::cos(a.theta_min * kDeg);
    for (int i = 0; i < a.viewpoints; ++i)
      targets.push_back({std::acos(rng.uniform(c0, c1)) / kDeg, rng.uniform(a.phi_min, a.phi_max)});
  }
  const std::size_t per_object = given.empty() ? targets.size() : given.size();

  io::DatasetInfo info;
  info.name = set.name;
  info.rig = "inhand";
  const Intrinsics k = ro.geometry.intrinsics;
  info.sensors["left"] = {io::SensorKind::kColor, PinholeCamera(k), 1e-4};
  if (!a.no_stereo) info.sensors["right"] = {io::SensorKind::kColor, PinholeCamera(k), 1e-4};
  info.sensors["left_depth"] = {io::SensorKind::kDepth, PinholeCamera(k), 1e-4};
  info.extra = {{"generator", "mop synth inhand"},
                {"seed", a.seed},
                {"object_set", set.spec.is_null() ? spec : set.spec},
                {"grasp_rotation_deg", a.grasp},
                {"encoder_noise_deg", a.encoder_noise_deg},
                {"joint_names", arm.jointNames()},
                {"baseline_m", ro.geometry.baseline_m},
                {"main_eye", "left"}};
  const std::string grasp_inst = instanceName(a.grasp);
  // One category per distinct category of the set; objects that share a category (two cups of
  // one kind, say) become instances of it named after the object.
  std::map<std::string, int> per_category;
  for (const auto* o : objects) ++per_category[o->category];
  std::vector<std::string> inst_of;
  for (const auto* o : objects) {
    inst_of.push_back(per_category[o->category] > 1 ? o->name + "-" + grasp_inst : grasp_inst);
    auto it = std::find_if(info.categories.begin(), info.categories.end(),
                           [&](const io::CategorySpec& c) { return c.name == o->category; });
    if (it == info.categories.end())
      info.categories.push_back({o->category, {{inst_of.back(), Json::object()}}});
    else
      it->instances.push_back({inst_of.back(), Json::object()});
  }
  io::DatasetWriter writer(a.out, info);

  Progress progress("synth inhand", objects.size() * per_object, g.progress());
  std::size_t written = 0, skipped = 0;
  double err_sum = 0, err_max = 0;
  std::size_t solved = 0;
  for (std::size_t oi = 0; oi < objects.size(); ++oi) {
    const sim::ObjectEntry& obj = *objects[oi];
    rig.setObject(obj.model);
    const std::string& inst = inst_of[oi];
    writer.declareInstance(obj.category,
                           {inst, {{"object", obj.name}, {"object_offset_m", rig.objectOffset()}}});
    std::unique_ptr<sim::ViewpointJointTable> table;
    for (std::size_t vi = 0; vi < per_object; ++vi) {
      io::ViewKey key{obj.category, inst, static_cast<int>(vi)};
      if (writer.hasView(key)) {
        ++skipped;
        progress.advance();
        continue;
      }
      Eigen::VectorXd q;
      Json target = nullptr;
      if (!given.empty()) {
        q = given[vi];
      } else {
        if (!table) {
          sim::ViewpointTableOptions to;
          to.samples = a.table_samples;
          to.seed = deriveSeed(a.seed, 0x7ab);
          table = std::make_unique<sim::ViewpointJointTable>(rig.geometry(), to);
        }
        const sim::JointSolution sol = table->solve(targets[vi]);
        q = sol.q;
        err_sum += sol.error_deg;
        err_max = std::max(err_max, sol.error_deg);
        ++solved;
        target = {{"theta_deg", targets[vi].theta_deg},
                  {"phi_deg", targets[vi].phi_deg},
                  {"error_deg", sol.error_deg}};
      }
      const sim::InHandView v = rig.render(q, deriveSeed(a.seed, oi * 100000 + vi));
      io::ViewRecord rec;
      rec.key = key;
      rec.color["left"] = v.color;
      if (!a.no_stereo) rec.color["right"] = v.second_color;
      rec.depth["left_depth"] = v.depth;
      rec.mask["left"] = v.mask;
      rec.T_object_in_world = v.T_model_in_root;
      rec.T_camera_in_world["left"] = v.state.main_camera.T_camera_in_world();
      rec.T_camera_in_world["left_depth"] = v.state.main_camera.T_camera_in_world();
      if (!a.no_stereo) rec.T_camera_in_world["right"] = v.state.second_camera.T_camera_in_world();
      rec.joint_positions.assign(v.q_reported.data(), v.q_reported.data() + v.q_reported.size());
      rec.extra = v.extraJson(arm);
      rec.extra["object"] = obj.name;
      if (!target.is_null()) rec.extra["target_viewpoint"] = target;
      writer.writeView(rec);
      ++written;
      progress.advance();
    }
  }
  progress.finish();
  if (!a.contact_sheet.empty()) writeContactSheet(a.out, a.contact_sheet);
  if (a.json) {
    Json j = {{"set", set.name},           {"out", a.out},
              {"objects", objects.size()}, {"views_written", written},
              {"views_skipped", skipped},  {"triangles", rig.triangleCount()}};
    if (solved) {
      j["viewpoint_error_mean_deg"] = err_sum / static_cast<double>(solved);
      j["viewpoint_error_max_deg"] = err_max;
    }
    printJson(j);
  }
}

}  // namespace

void registerSynthInhandCommand(CLI::App& app, const GlobalOptions& g) {
  CLI::App* synth = synthCommand(app);  // shared with the turntable and table-top rigs
  auto a = std::make_shared<SynthInhandArgs>();
  auto* cmd = synth->add_subcommand(
      "inhand", "render the iCub in-hand rig holding each object of a set (sec. 3.1, 3.3.1)");
  cmd->add_option("--set", a->set,
                  "object set: boxes24, cups-dots, brown-cups, teaboxes, office8, or a "
                  "mop-object-set JSON file "
                  "(required unless --reachability)");
  cmd->add_option("--objects", a->objects, "comma-separated subset of the set's objects");
  cmd->add_option("--viewpoints", a->viewpoints,
                  "viewpoints per object, area-uniform on the band (default 12)");
  cmd->add_option("--theta-min", a->theta_min, "lower elevation of the band [deg] (default 0)");
  cmd->add_option("--theta-max", a->theta_max, "upper elevation of the band [deg] (default 90)");
  cmd->add_option("--phi-min", a->phi_min, "lower azimuth of the band [deg] (default 160)");
  cmd->add_option("--phi-max", a->phi_max, "upper azimuth of the band [deg] (default 270)");
  cmd->add_option(
      "--joints", a->joints_file,
      "JSON file {\"joints_deg\": [[10 angles], …]}: render these configurations instead");
  cmd->add_option("--seed", a->seed, "seed of viewpoints, noise and the joint table (default 1)");
  cmd->add_option("--grasp-rotation", a->grasp, "object rotation about the hand's x,y,z axes [deg]")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--encoder-noise", a->encoder_noise_deg,
                  "std. dev. of the reported joint angles [deg]");
  cmd->add_option("--pixel-noise", a->pixel_noise,
                  "std. dev. of the colour noise [8-bit levels] (default 2.5)");
  cmd->add_flag("--no-stereo", a->no_stereo, "render only the left eye");
  cmd->add_option("--table-samples", a->table_samples,
                  "joint samples of the viewpoint->joint table (default 20000)");
  cmd->add_option("--out", a->out, "output dataset directory");
  cmd->add_option("--dump-set", a->dump_set, "write the object set as mop-object-set JSON");
  cmd->add_option("--contact-sheet", a->contact_sheet,
                  "also write a mosaic of the left-eye views (.png or .jpg)");
  cmd->add_option("--reachability", a->reachability,
                  "sample N joint configurations and print the reachable part of the view sphere");
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([a, &g]() { runSynthInhand(*a, g); });
}

}  // namespace mop::cli
