// The Kinect model against the real Kinect frames (docs/sim.md, "Kinect model"): for each real
// frame of ../shared/data/kinect-frames, the floor plane is found (RANSAC), and a simulated
// frame of the same geometry (camera height and tilt from that plane; a lid-like board and a
// box standing on a dark floor) is rendered through mop::sim::KinectSensor. Both get the same
// statistics, printed as JSON:
//  - residual of the floor plane's inliers per 0.2 m of depth (std, robust std) [mm],
//  - missing pixels: overall, in the registration border, inside; horizontal runs of missing
//    pixels bounded by a depth jump (> 3 cm): on which side of the near surface they lie and
//    their width against f·|x|·(1/z_near − 1/z_far) for the projector (x = 5 cm).
//   build/examples/example_kinect_statistics ../shared/data/kinect-frames > stats.json
//   build/examples/example_kinect_statistics ../shared/data/kinect-frames --images docs/images

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "mop/core/json.hpp"
#include "mop/core/rgbd_frame.hpp"
#include "mop/io/image.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/scene/supporting_plane.hpp"
#include "mop/sim/kinect_model.hpp"
#include "mop/sim/object_set.hpp"

using namespace mop;
namespace fs = std::filesystem;

namespace {

Json statistics(const RgbdFrame& f, const sim::KinectOptions& ko) {
  const CloudXYZRGBA::Ptr cloud = toOrganizedCloud(f);
  scene::PlaneOptions po;
  po.distance_threshold = 0.02;
  const scene::SupportingPlane plane = scene::findSupportingPlane(*cloud, po);
  Json out;
  out["plane"] = std::vector<double>(plane.coefficients.data(), plane.coefficients.data() + 4);
  // Residuals per depth bin.
  std::map<int, std::vector<double>> bins;
  for (int i : plane.inliers) {
    const auto& p = (*cloud)[static_cast<std::size_t>(i)];
    const double r =
        plane.coefficients.head<3>().dot(Eigen::Vector3d(p.x, p.y, p.z)) + plane.coefficients[3];
    bins[static_cast<int>(std::floor(p.z / 0.2))].push_back(r);
  }
  Json res = Json::array();
  for (auto& [b, r] : bins) {
    if (r.size() < 500) continue;
    double mean = 0, sq = 0;
    for (double x : r) mean += x;
    mean /= r.size();
    for (double x : r) sq += (x - mean) * (x - mean);
    std::vector<double> dev;
    for (double x : r) dev.push_back(std::abs(x - mean));
    std::nth_element(dev.begin(), dev.begin() + dev.size() / 2, dev.end());
    res.push_back({{"z", (b + 0.5) * 0.2},
                   {"n", r.size()},
                   {"std_mm", 1000 * std::sqrt(sq / r.size())},
                   {"robust_std_mm", 1000 * 1.4826 * dev[dev.size() / 2]}});
  }
  out["plane_residual"] = res;
  // Local noise: least-squares planes on 12 × 12 px patches of floor inliers (no missing pixel),
  // residual std per patch, median per 0.2 m of depth: removes the floor's unevenness and the
  // sensor's low-frequency distortion, leaves the pixel noise and quantisation.
  {
    cv::Mat inlier(f.depth.size(), CV_8UC1, cv::Scalar(0));
    for (int i : plane.inliers) inlier.data[i] = 1;
    std::map<int, std::vector<double>> patch;
    const int P = 12;
    for (int v0 = 0; v0 + P <= f.depth.rows; v0 += P)
      for (int u0 = 0; u0 + P <= f.depth.cols; u0 += P) {
        if (cv::countNonZero(inlier(cv::Rect(u0, v0, P, P))) < P * P) continue;
        Eigen::MatrixXd A(P * P, 3);
        Eigen::VectorXd b(P * P);
        double zsum = 0;
        for (int k = 0; k < P * P; ++k) {
          const auto& p =
              (*cloud)[static_cast<std::size_t>((v0 + k / P) * f.depth.cols + u0 + k % P)];
          A.row(k) << p.x, p.y, 1.0;
          b[k] = p.z;
          zsum += p.z;
        }
        const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
        const double rms = std::sqrt((A * x - b).squaredNorm() / (P * P - 3));
        patch[static_cast<int>(std::floor(zsum / (P * P) / 0.2))].push_back(rms);
      }
    Json local = Json::array();
    for (auto& [bin, r] : patch) {
      if (r.size() < 20) continue;
      std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
      local.push_back({{"z", (bin + 0.5) * 0.2},
                       {"patches", r.size()},
                       {"median_std_mm", 1000 * r[r.size() / 2]}});
    }
    out["local_noise"] = local;
  }
  // Missing pixels.
  const cv::Mat& d = f.depth;
  const int W = d.cols, H = d.rows;
  auto missing = [&](int v, int u) { return !(d.at<float>(v, u) > 0); };
  std::size_t all = 0, border = 0, inner = 0, inner_px = 0;
  const int bt = 20, bb = 8, bl = 4, br = 34;  // border band of the real frames, with margin
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const bool in = v >= bt && v < H - bb && u >= bl && u < W - br;
      inner_px += in;
      if (!missing(v, u)) continue;
      ++all;
      (in ? inner : border) += 1;
    }
  std::size_t right_of_near = 0, left_of_near = 0, other_runs = 0;
  Json widths = Json::array();
  for (int v = bt; v < H - bb; ++v)
    for (int u = bl; u < W - br;) {
      if (!missing(v, u)) {
        ++u;
        continue;
      }
      const int s = u;
      while (u < W - br && missing(v, u)) ++u;
      if (s == bl || u == W - br) continue;
      const double a = d.at<float>(v, s - 1), b = d.at<float>(v, u);
      const int w = u - s;
      if (std::abs(a - b) <= 0.03) {
        other_runs += static_cast<std::size_t>(w);
        continue;
      }
      (a < b ? right_of_near : left_of_near) +=
          static_cast<std::size_t>(w);  // a nearer: hole right of it
      const double zn = std::min(a, b), zf = std::max(a, b);
      // Against the device geometry: the projector 5 cm beside the colour camera.
      widths.push_back({w, ko.intrinsics.fx * 0.05 * (1 / zn - 1 / zf), a < b ? "right" : "left"});
    }
  out["missing"] = {{"fraction", double(all) / (W * H)},
                    {"border_fraction", double(border) / (W * H - inner_px)},
                    {"inner_fraction", double(inner) / inner_px},
                    {"edge_run_pixels_right_of_near", right_of_near},
                    {"edge_run_pixels_left_of_near", left_of_near},
                    {"other_inner_run_pixels", other_runs}};
  out["edge_runs"] = widths;
  return out;
}

//! A frame of the real frames' geometry: camera at the plane's height and tilt over a floor,
//! a board (a laptop's lid on its base) and a box 1 m ahead.
RgbdFrame simulatedFrame(sim::Renderer& renderer, const sim::KinectSensor& sensor,
                         const Eigen::Vector4d& plane, std::uint64_t seed) {
  auto model = [](const std::string& json) {
    return sim::objectFromJson(Json::parse(json), "stats").model;
  };
  sim::Scene scene;
  scene.objects.push_back({model(R"({"name":"floor","parts":[{"box":{"size":[8,8,0.02]},
      "transform":{"translation":[0,0,-0.01]},"material":{"color":[0.25,0.25,0.27],"tof_reflectance":0.3,
      "texture":{"width":256,"height":256,"background":"#ffffff","layers":[{"type":"noise","amplitude":0.3,"scale":0.02}]}}}]})"),
                           Eigen::Isometry3d::Identity(), 1});
  scene.objects.push_back({model(R"({"name":"laptop","parts":[
      {"box":{"size":[0.33,0.23,0.02]},"transform":{"translation":[0,0,0.01]},"material":{"color":[0.8,0.8,0.82]}},
      {"box":{"size":[0.33,0.012,0.22]},"transform":{"translation":[0,0.115,0.11],"rotation_deg":[-10,0,0]},
       "material":{"color":[0.8,0.8,0.82]}}]})"),
                           Eigen::Isometry3d(Eigen::Translation3d(-0.1, 1.0, 0)), 2});
  scene.objects.push_back({model(R"({"name":"box","parts":[{"box":{"size":[0.14,0.25,0.11]},
      "transform":{"translation":[0,0,0.055]},"material":{"color":[0.9,0.9,0.95]}}]})"),
                           Eigen::Isometry3d(Eigen::Translation3d(0.17, 1.0, 0) *
                                             Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())),
                           3});
  scene.ambient = sim::Rgb(0.4f, 0.4f, 0.4f);
  // Camera over the floor origin's −y side: height = plane distance, optical axis at the
  // plane normal's angle, looking along +y.
  const double h = std::abs(plane[3]),
               c = std::abs(plane[2]) / plane.head<3>().norm();  // cos(axis, normal)
  const double depression = M_PI / 2 - std::acos(c);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1, 0, 0);
  R.col(2) = Eigen::Vector3d(0, std::cos(depression), -std::sin(depression));
  R.col(1) = R.col(2).cross(R.col(0));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0, 1.0 - h / std::tan(depression), h);
  const sim::KinectImage k = sensor.render(renderer, scene, T, seed);
  RgbdFrame f;
  f.color = k.color;
  f.depth = k.depth;
  f.camera = sensor.camera(T);
  return f;
}

cv::Mat colorDepth(const cv::Mat& d) {
  cv::Mat d8;
  d.convertTo(d8, CV_8U, 255.0 / 1.4, -255.0 * 0.6 / 1.4);
  cv::Mat c;
  cv::applyColorMap(d8, c, cv::COLORMAP_JET);
  c.setTo(cv::Scalar::all(0), ~(d > 0));
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: example_kinect_statistics KINECT_FRAMES_DIR [--images DIR]\n";
    return 2;
  }
  const std::string images = argc >= 4 && std::string(argv[2]) == "--images" ? argv[3] : "";
  std::vector<std::string> xmls;
  for (const auto& e : fs::directory_iterator(argv[1]))
    if (e.path().extension() == ".xml") xmls.push_back(e.path().string());
  std::sort(xmls.begin(), xmls.end());
  sim::Renderer renderer;
  const sim::KinectSensor sensor;
  Json doc = {{"real", Json::array()}, {"sim", Json::array()}};
  for (std::size_t i = 0; i < xmls.size(); ++i) {
    const RgbdFrame real = io::readKinectFrame(xmls[i]);
    Json r = statistics(real, sensor.options());
    r["file"] = fs::path(xmls[i]).stem().string();
    const Eigen::Vector4d plane(r["plane"][0], r["plane"][1], r["plane"][2], r["plane"][3]);
    const RgbdFrame sim = simulatedFrame(renderer, sensor, plane, 100 + i);
    Json s = statistics(sim, sensor.options());
    s["file"] = "sim_of_" + r["file"].get<std::string>();
    doc["real"].push_back(r);
    doc["sim"].push_back(s);
    if (!images.empty() && i == 0) {
      cv::Mat top, bottom, sheet;
      cv::hconcat(colorDepth(real.depth), real.color, top);
      cv::hconcat(colorDepth(sim.depth), sim.color, bottom);
      cv::vconcat(top, bottom, sheet);
      cv::resize(sheet, sheet, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      io::writeImageAtomic((fs::path(images) / "kinect_real_vs_sim.png").string(), sheet);
    }
  }
  std::cout << doc.dump(1) << "\n";
  return 0;
}
