// Speed of the ToF → colour registration of sec. 2.3.1 at the dissertation's sizes: 204×204 ToF
// depth upsampled ×3 to 612×612, colour 1388×1038 with lens distortion.
// Peer: OpenCV's cv::rgbd::registerDepth on the same upsampled depth and cameras (it produces a
// depth image in the colour camera, without colour sampling or lens undistortion of the depth
// camera, so it does less work; the ratio bounds our overhead).
//   build/bench/bench_fusion --benchmark_format=json

#include <benchmark/benchmark.h>

#include <opencv2/rgbd.hpp>

#include "mop/core/rng.hpp"
#include "mop/fusion/tof_to_color.hpp"

using namespace mop;

namespace {

struct Scene {
  Scene() {
    cal.color = PinholeCamera({1500, 1500, 693.5, 518.5, 1388, 1038}, {-0.1, 0.05, 0, 0, 0});
    cal.tof = PinholeCamera({250, 250, 101.5, 101.5, 204, 204});
    cal.T_tof_in_color = Eigen::Isometry3d::Identity();
    cal.T_tof_in_color.rotate(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()));
    cal.T_tof_in_color.translation() = Eigen::Vector3d(0.05, 0.02, 0.0);
    depth.create(204, 204, CV_32FC1);
    Rng rng(1);
    for (int v = 0; v < 204; ++v)
      for (int u = 0; u < 204; ++u)
        depth.at<float>(v, u) = static_cast<float>(0.8 + 0.001 * (u + v) + rng.uniform(0, 0.002));
    color.create(1038, 1388, CV_8UC3);
    cv::randu(color, 0, 255);
  }
  io::TofColorCalibration cal;
  cv::Mat depth, color;
};

Scene& scene() {
  static Scene s;
  return s;
}

void BM_MopTofToColor(benchmark::State& state) {
  Scene& s = scene();
  const fusion::TofToColorRegistration reg(s.cal);
  for (auto _ : state) {
    fusion::FusedView f = reg.fuse(s.color, s.depth);
    benchmark::DoNotOptimize(f.points.data);
  }
  state.counters["valid"] = static_cast<double>(reg.fuse(s.color, s.depth).validCount());
}
BENCHMARK(BM_MopTofToColor)->Unit(benchmark::kMillisecond);

void BM_MopUpsampleOnly(benchmark::State& state) {
  Scene& s = scene();
  const fusion::TofToColorRegistration reg(s.cal);
  for (auto _ : state) {
    cv::Mat up = reg.upsampleDepth(s.depth);
    benchmark::DoNotOptimize(up.data);
  }
}
BENCHMARK(BM_MopUpsampleOnly)->Unit(benchmark::kMillisecond);

void BM_OpenCvRegisterDepth(benchmark::State& state) {
  Scene& s = scene();
  const fusion::TofToColorRegistration reg(s.cal);
  const cv::Mat up = reg.upsampleDepth(s.depth);
  const Intrinsics kt = reg.upsampledTofCamera().intrinsics();
  const Intrinsics kc = s.cal.color.intrinsics();
  const Distortion& d = s.cal.color.distortion();
  const cv::Matx33f Kt(kt.fx, 0, kt.cx, 0, kt.fy, kt.cy, 0, 0, 1);
  const cv::Matx33f Kc(kc.fx, 0, kc.cx, 0, kc.fy, kc.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<float>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
  cv::Matx44f Rt;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) Rt(r, c) = static_cast<float>(s.cal.T_tof_in_color.matrix()(r, c));
  for (auto _ : state) {
    cv::Mat registered;
    cv::rgbd::registerDepth(Kt, Kc, D, Rt, up, cv::Size(1388, 1038), registered);
    benchmark::DoNotOptimize(registered.data);
  }
}
BENCHMARK(BM_OpenCvRegisterDepth)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
