#include "mop/bench/feature_benchmark.hpp"

#include <omp.h>
#include <pcl/features/3dsc.h>
#include <pcl/features/esf.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/features/bag_of_words.hpp"
#include "mop/features/registry.hpp"
#include "mop/features/shape_context_3d.hpp"
#include "mop/fusion/tof_to_color.hpp"
#include "mop/io/calibration.hpp"
#include "mop/sim/household.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/turntable.hpp"
#include "surface_points.hpp"

namespace mop::features {

void FeatureBenchmarkOptions::validate() const {
  requireField(repetitions >= 1, "FeatureBenchmarkOptions.repetitions", repetitions,
               "must be >= 1");
}

ObjectView fusedBenchView(const cv::Mat& color, const cv::Mat& color_mask, const cv::Mat& tof_depth,
                          const io::TofColorCalibration& calibration, int size,
                          std::uint64_t seed) {
  requireField(size >= 16, "fusedBenchView size", size, "must be >= 16 px");
  if (color_mask.type() != CV_8UC1 || color_mask.size() != color.size())
    throw DataError("fusedBenchView: the object mask must be CV_8UC1 of the colour image's size");
  const fusion::TofToColorRegistration reg(calibration);
  const fusion::FusedView f = reg.fuse(color, tof_depth);
  if (f.points.cols < size || f.points.rows < size)
    throw DataError("fusedBenchView: the fused view is " + std::to_string(f.points.cols) + "x" +
                    std::to_string(f.points.rows) + ", smaller than the " + std::to_string(size) +
                    " px window (render the ToF camera at full resolution)");
  // The object mask on the fused grid: valid fused pixels whose colour pixel is on the object.
  cv::Mat mask = f.valid.clone();
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<std::uint8_t>(y, x)) continue;
      const cv::Vec2f u = f.color_coords.at<cv::Vec2f>(y, x);
      const int ux = static_cast<int>(std::lround(u[0])), uy = static_cast<int>(std::lround(u[1]));
      const bool in = ux >= 0 && uy >= 0 && ux < color_mask.cols && uy < color_mask.rows &&
                      color_mask.at<std::uint8_t>(uy, ux);
      if (!in) mask.at<std::uint8_t>(y, x) = 0;
    }
  if (cv::countNonZero(mask) == 0)
    throw DataError("fusedBenchView: no fused pixel lies on the object");
  const cv::Rect box = cv::boundingRect(mask);
  const int x0 = std::clamp(box.x + box.width / 2 - size / 2, 0, mask.cols - size);
  const int y0 = std::clamp(box.y + box.height / 2 - size / 2, 0, mask.rows - size);
  const cv::Rect win(x0, y0, size, size);
  ObjectView v;
  v.color = f.color(win).clone();
  v.mask = mask(win).clone();
  v.points = f.points(win).clone();
  Intrinsics k = f.camera.intrinsics();
  k.cx -= x0;
  k.cy -= y0;
  k.width = size;
  k.height = size;
  v.camera = PinholeCamera(k, f.camera.distortion(), f.camera.T_camera_in_world());
  v.seed = seed;
  return v;
}

namespace {

//! Keeps the optimiser from dropping a result.
template <typename T>
void keep(const T& x) {
  static volatile std::size_t sink;
  sink = sink + reinterpret_cast<std::uintptr_t>(&x);
}

}  // namespace

std::vector<BenchItem> descriptorBenchItems(const ObjectView& view) {
  std::vector<BenchItem> items;
  const DescriptorRegistry registry = builtinRegistry();
  for (const std::string& name : registry.names()) {
    const DescriptorInstance d = registry.create(name);
    if (d.global) {
      auto g = d.global;
      items.push_back({name, [g](const ObjectView& v) { keep(g->compute(v)); }});
      continue;
    }
    // Bag of words: local descriptors + quantisation. The vocabulary (untimed) comes from this
    // view's own local descriptors, k = min(50, their number).
    const cv::Mat locals = d.local->computeLocal(view);
    if (locals.rows == 0) {
      auto l = d.local;
      items.push_back({name, [l](const ObjectView& v) { keep(l->computeLocal(v)); }});
      continue;
    }
    VocabularyOptions vo;
    vo.words = std::min(vo.words, locals.rows);
    vo.attempts = 1;
    auto bow =
        std::make_shared<BowDescriptor>(d.local, Vocabulary::build({locals}, vo, name, d.options));
    items.push_back({name, [bow](const ObjectView& v) { keep(bow->compute(v)); }});
  }
  return items;
}

std::vector<BenchItem> peerBenchItems(const ObjectView& view) {
  std::vector<BenchItem> items;
  if (!view.color.empty()) {
    cv::Mat grey;
    cv::cvtColor(view.color, grey, cv::COLOR_BGR2GRAY);
    const cv::Mat mask = view.mask.clone();
    auto sift = cv::SIFT::create();
    items.push_back({"opencv_sift", [grey, mask, sift](const ObjectView&) {
                       std::vector<cv::KeyPoint> kp;
                       cv::Mat desc;
                       sift->detectAndCompute(grey, mask, kp, desc);
                       keep(desc);
                     }});
    cv::Rect box = mask.empty() ? cv::Rect(0, 0, grey.cols, grey.rows) : cv::boundingRect(mask);
    box.width = std::max(16, box.width / 8 * 8);
    box.height = std::max(16, box.height / 8 * 8);
    box &= cv::Rect(0, 0, grey.cols, grey.rows);
    if (box.width >= 16 && box.height >= 16) {
      box.width = box.width / 8 * 8;
      box.height = box.height / 8 * 8;
      const cv::Mat crop = grey(box).clone();
      auto hog = std::make_shared<cv::HOGDescriptor>(
          cv::Size(box.width, box.height), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
      items.push_back({"opencv_hog", [crop, hog](const ObjectView&) {
                         std::vector<float> d;
                         hog->compute(crop, d);
                         keep(d);
                       }});
    }
  }

  // PCL 3DSC on SC3D's support points, keypoints and normals.
  const ShapeContext3D sc3d;
  const ShapeContext3DInput in = sc3d.prepare(view);
  if (!in.keypoints.empty()) {
    auto surface = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const auto& p : in.support) {
      surface->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      normals->push_back(pcl::Normal(nan, nan, nan));
    }
    for (std::size_t k = 0; k < in.keypoints.size(); ++k) {
      pcl::Normal& n = (*normals)[static_cast<std::size_t>(in.keypoints[k])];
      n.normal_x = in.normals[k].x();
      n.normal_y = in.normals[k].y();
      n.normal_z = in.normals[k].z();
    }
    auto indices = std::make_shared<pcl::Indices>(in.keypoints.begin(), in.keypoints.end());
    const double radius = sc3d.options().radius, min_radius = sc3d.options().min_radius;
    items.push_back(
        {"pcl_3dsc", [surface, normals, indices, radius, min_radius](const ObjectView&) {
           pcl::ShapeContext3DEstimation<pcl::PointXYZ, pcl::Normal, pcl::ShapeContext1980> est;
           est.setInputCloud(surface);
           est.setInputNormals(normals);
           est.setIndices(indices);
           est.setRadiusSearch(radius);
           est.setMinimalRadius(min_radius);
           est.setPointDensityRadius(radius / 5.0);
           pcl::PointCloud<pcl::ShapeContext1980> out;
           est.compute(out);
           keep(out);
         }});
  }

  const std::vector<Eigen::Vector3f> pts = detail::collectObjectPoints(view, 1);
  if (pts.size() >= 3) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& p : pts) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    items.push_back({"pcl_esf", [cloud](const ObjectView&) {
                       pcl::ESFEstimation<pcl::PointXYZ, pcl::ESFSignature640> est;
                       est.setInputCloud(cloud);
                       pcl::PointCloud<pcl::ESFSignature640> out;
                       est.compute(out);
                       keep(out);
                     }});
  }
  return items;
}

ItemTiming timeItem(const BenchItem& item, const ObjectView& view, int threads, int repetitions) {
  const int omp_before = omp_get_max_threads();
  const int cv_before = cv::getNumThreads();
  omp_set_num_threads(threads);
  cv::setNumThreads(threads);
  std::vector<double> ms, cpu;
  try {
    item.run(view);  // warm-up
    for (int i = 0; i < repetitions; ++i) {
      const std::clock_t c0 = std::clock();
      const auto t0 = std::chrono::steady_clock::now();
      item.run(view);
      const auto t1 = std::chrono::steady_clock::now();
      const std::clock_t c1 = std::clock();
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      cpu.push_back(1000.0 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC);
    }
  } catch (...) {
    omp_set_num_threads(omp_before);
    cv::setNumThreads(cv_before);
    throw;
  }
  omp_set_num_threads(omp_before);
  cv::setNumThreads(cv_before);
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  ItemTiming t;
  t.min_ms = *std::min_element(ms.begin(), ms.end());
  t.ms = median(ms);
  t.cpu_ms = median(cpu);
  return t;
}

Json runFeatureBenchmark(const ObjectView& view, const FeatureBenchmarkOptions& options,
                         const ProgressOptions& progress) {
  options.validate();
  const std::vector<BenchItem> ours = descriptorBenchItems(view);
  const std::vector<BenchItem> peers = peerBenchItems(view);
  Progress bar("bench features", 2 * ours.size() + peers.size(), progress);
  Json j;
  j["descriptors"] = Json::object();
  double total1 = 0, total2 = 0, cpu1 = 0;
  for (const BenchItem& item : ours) {
    const ItemTiming t1 = timeItem(item, view, 1, options.repetitions);
    bar.advance();
    const ItemTiming t2 = timeItem(item, view, 2, options.repetitions);
    bar.advance();
    j["descriptors"][item.name] = {{"ms_1core", t1.ms},         {"ms_2core", t2.ms},
                                   {"min_ms_1core", t1.min_ms}, {"min_ms_2core", t2.min_ms},
                                   {"cpu_ms_1core", t1.cpu_ms}, {"cpu_ms_2core", t2.cpu_ms}};
    total1 += t1.ms;
    total2 += t2.ms;
    cpu1 += t1.cpu_ms;
  }
  j["total_ms_1core"] = total1;
  j["total_ms_2core"] = total2;
  j["total_cpu_ms_1core"] = cpu1;
  j["peers"] = Json::object();
  for (const BenchItem& item : peers) {
    const ItemTiming t = timeItem(item, view, 1, options.repetitions);
    j["peers"][item.name] = {
        {"ms", t.ms}, {"min_ms", t.min_ms}, {"cpu_ms", t.cpu_ms}, {"threads", 1}};
    bar.advance();
  }
  bar.finish();
  std::size_t object_pixels = detail::collectObjectPoints(view, 1).size();
  j["view"] = {
      {"width", view.points.cols}, {"height", view.points.rows}, {"object_points", object_pixels}};
  j["repetitions"] = options.repetitions;
  return j;
}

Json runHouseholdBenchmark(const HouseholdBenchRun& run, const ProgressOptions& progress) {
  const ObjectView view = householdBenchView(run.category, run.instance, run.seed);
  Json j = runFeatureBenchmark(view, run.benchmark, progress);
  j["view"]["source"] = "mop::sim turntable rig, household " + run.category + " instance " +
                        std::to_string(run.instance) + " (seed " + std::to_string(run.seed) +
                        "), view 0, ToF 204x204 fused into colour 1388x1038, 612x612 around the "
                        "object";
  return j;
}

ObjectView householdBenchView(const std::string& category, int instance, std::uint64_t seed) {
  sim::TurntableRig rig;  // defaults: 1388x1038 colour, 204x204 ToF (-> 612x612 fused)
  const sim::ObjectEntry object =
      sim::objectFromJson(sim::householdObject(category, instance, seed), "bench features");
  const sim::TurntableView tv = rig.renderView(object, 0, seed);
  return fusedBenchView(tv.left, tv.left_mask, tv.tof.depth,
                        rig.datasetInfo("bench").fusionCalibration(), 612, seed);
}

std::string featureBenchmarkTable(const Json& j) {
  std::string out;
  char line[128];
  auto add = [&](int n) { out.append(line, static_cast<std::size_t>(std::max(0, n))); };
  add(std::snprintf(line, sizeof line, "%-14s %10s %10s\n", "descriptor", "ms 1 core",
                    "ms 2 cores"));
  for (const auto& [name, t] : j["descriptors"].items())
    add(std::snprintf(line, sizeof line, "%-14s %10.2f %10.2f\n", name.c_str(),
                      t["ms_1core"].get<double>(), t["ms_2core"].get<double>()));
  add(std::snprintf(line, sizeof line, "%-14s %10.2f %10.2f\n", "total",
                    j["total_ms_1core"].get<double>(), j["total_ms_2core"].get<double>()));
  add(std::snprintf(line, sizeof line, "\n%-14s %10s\n", "peer", "ms"));
  for (const auto& [name, t] : j["peers"].items())
    add(std::snprintf(line, sizeof line, "%-14s %10.2f\n", name.c_str(), t["ms"].get<double>()));
  return out;
}

}  // namespace mop::features
