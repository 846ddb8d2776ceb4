#include "mop/active/viz.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/io/image.hpp"

namespace mop::active {

std::string TrialRecord::summaryText() const {
  std::ostringstream s;
  for (std::size_t i = 0; i < steps.size(); ++i)
    s << "view " << i << ": theta " << steps[i].theta_deg << " phi " << steps[i].phi_deg << " -> "
      << steps[i].decision << " (entropy " << steps[i].entropy << ")\n";
  s << "decision: " << decision << (decision == object ? " (correct)" : " (wrong)") << "\n";
  return s.str();
}

TrialRecord trialRecord(const TrialResult& r, const std::vector<std::string>& names,
                        const std::string& recognizer, bool planned, bool boosting) {
  auto name = [&](int k) {
    return k >= 0 && k < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(k)]
                                                        : std::string();
  };
  TrialRecord t;
  for (const auto& st : r.steps) {
    TrialRecord::Step s;
    s.theta_deg = rad2deg(st.viewpoint.theta);
    s.phi_deg = rad2deg(st.viewpoint.phi);
    s.decision = name(st.decision);
    s.entropy = st.entropy;
    for (Eigen::Index k = 0; k < st.probabilities.size(); ++k)
      s.probabilities[name(static_cast<int>(k))] = st.probabilities[k];
    t.steps.push_back(std::move(s));
  }
  t.object = name(r.true_object);
  t.decision = r.steps.empty() ? "" : name(r.steps.back().decision);
  t.correct = !r.steps.empty() && r.steps.back().decision == r.true_object;
  t.recognizer = recognizer;
  t.planned = planned;
  t.boosting = boosting;
  t.views = r.views;
  return t;
}

Json trialJson(const TrialResult& r, const std::vector<std::string>& names,
               const std::string& recognizer, bool planned, bool boosting) {
  return trialRecord(r, names, recognizer, planned, boosting).toJson();
}

Json TrialRecord::toJson() const {
  Json js = Json::array();
  for (const Step& st : steps)
    js.push_back({{"theta_deg", st.theta_deg},
                  {"phi_deg", st.phi_deg},
                  {"decision", st.decision},
                  {"entropy", st.entropy},
                  {"probabilities", st.probabilities}});
  return {{"format", kTrialFormat}, {"version", kTrialVersion},
          {"object", object},       {"decision", decision},
          {"correct", correct},     {"recognizer", recognizer},
          {"planned", planned},     {"boosting", boosting},
          {"views", views},         {"steps", js}};
}

TrialRecord TrialRecord::fromJson(const Json& j, const std::string& where) {
  requireResultFormat(j, kTrialFormat, kTrialVersion, where, "mop active recognize --viz DIR");
  TrialRecord t;
  t.object = requireJson<std::string>(j, "object", where);
  t.decision = requireJson<std::string>(j, "decision", where);
  t.correct = requireJson<bool>(j, "correct", where);
  t.recognizer = requireJson<std::string>(j, "recognizer", where);
  t.planned = requireJson<bool>(j, "planned", where);
  t.boosting = requireJson<bool>(j, "boosting", where);
  t.views = requireJson<int>(j, "views", where);
  if (!j.contains("steps") || !j.at("steps").is_array() || j.at("steps").empty())
    throw IoError(where, "field 'steps': expected a non-empty array");
  const Json& steps = j.at("steps");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string w = where + ": steps[" + std::to_string(i) + "]";
    Step s;
    s.theta_deg = requireJson<double>(steps[i], "theta_deg", w);
    s.phi_deg = requireJson<double>(steps[i], "phi_deg", w);
    s.decision = requireJson<std::string>(steps[i], "decision", w);
    s.entropy = requireJson<double>(steps[i], "entropy", w);
    s.probabilities = requireJson<std::map<std::string, double>>(steps[i], "probabilities", w);
    if (!s.probabilities.count(t.object))
      throw IoError(w, "field 'probabilities' has no entry for the held object '" + t.object + "'");
    t.steps.push_back(std::move(s));
  }
  return t;
}

cv::Mat utilityRaster(const std::vector<std::pair<Viewpoint, double>>& candidates,
                      const ViewRegion& region, double step) {
  if (!(step > 0)) throw InvalidArgument("utilityRaster: step must be > 0");
  const int rows = static_cast<int>(std::ceil((region.theta_max - region.theta_min) / step)) + 1;
  const int cols = static_cast<int>(std::ceil((region.phi_max - region.phi_min) / step)) + 1;
  cv::Mat out(rows, cols, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  if (candidates.empty()) return out;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const Viewpoint v{region.theta_min + i * step, region.phi_min + j * step};
      double best = 1e300;
      float u = std::numeric_limits<float>::quiet_NaN();
      for (const auto& [c, cu] : candidates) {
        const double d = std::hypot(c.theta - v.theta, wrapAngle(c.phi - v.phi));
        if (d < best) {
          best = d;
          u = static_cast<float>(cu);
        }
      }
      // Cells of the coarse raster are ~8-10 degrees wide: fill up to that far.
      if (best <= std::max(3 * step, deg2rad(6.0))) out.at<float>(i, j) = u;
    }
  return out;
}

namespace {

constexpr int kPanel = 240;  // panel height [px]

cv::Mat heatmapPanel(const TrialStep& s, const ViewRegion& region) {
  const double step = deg2rad(1.0);
  cv::Mat u = utilityRaster(s.utility, region, step);
  cv::Mat panel(u.rows, u.cols, CV_8UC3, cv::Scalar(60, 60, 60));
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < u.rows; ++i)
    for (int j = 0; j < u.cols; ++j) {
      const float v = u.at<float>(i, j);
      if (std::isfinite(v)) {
        lo = std::min(lo, static_cast<double>(v));
        hi = std::max(hi, static_cast<double>(v));
      }
    }
  if (hi > lo) {
    cv::Mat gray(u.rows, u.cols, CV_8U, cv::Scalar(0));
    cv::Mat valid(u.rows, u.cols, CV_8U, cv::Scalar(0));
    for (int i = 0; i < u.rows; ++i)
      for (int j = 0; j < u.cols; ++j) {
        const float v = u.at<float>(i, j);
        if (!std::isfinite(v)) continue;
        gray.at<std::uint8_t>(i, j) =
            static_cast<std::uint8_t>(std::lround(255 * (v - lo) / (hi - lo)));
        valid.at<std::uint8_t>(i, j) = 255;
      }
    cv::Mat color;
    cv::applyColorMap(gray, color, cv::COLORMAP_JET);  // red = high expected gain (Fig. 40)
    color.copyTo(panel, valid);
  }
  const double scale = static_cast<double>(kPanel) / panel.rows;
  cv::resize(panel, panel, cv::Size(), scale, scale, cv::INTER_NEAREST);
  auto pixel = [&](const Viewpoint& v) {
    return cv::Point(
        static_cast<int>(std::lround((wrapAngle(v.phi - region.phi_min) / step) * scale)),
        static_cast<int>(std::lround(((v.theta - region.theta_min) / step) * scale)));
  };
  cv::circle(panel, pixel(s.viewpoint), 7, cv::Scalar(255, 255, 255), 2);
  if (!s.utility.empty())
    cv::drawMarker(panel, pixel(s.target), cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 16, 2);
  cv::putText(panel, "utility: theta down, phi across", {4, panel.rows - 6},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
  return panel;
}

cv::Mat barsPanel(const TrialStep& s, const std::vector<std::string>& names, int truth) {
  const int n = static_cast<int>(s.probabilities.size());
  const int row = std::max(10, std::min(22, (kPanel - 20) / std::max(n, 1)));
  cv::Mat panel(std::max(kPanel, 20 + row * n), 340, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(panel, "P(object), H = " + std::to_string(s.entropy).substr(0, 5), {4, 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  for (int k = 0; k < n; ++k) {
    const int y = 20 + k * row;
    const int w = static_cast<int>(std::lround(150 * s.probabilities[k]));
    const cv::Scalar col = k == truth ? cv::Scalar(60, 160, 60) : cv::Scalar(180, 120, 60);
    cv::rectangle(panel, {180, y + 1}, {180 + std::max(w, 1), y + row - 2}, col, cv::FILLED);
    const std::string label =
        k < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(k)] : std::to_string(k);
    cv::putText(panel, label.substr(0, 26), {4, y + row - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(0, 0, 0), 1);
  }
  return panel;
}

cv::Mat fitHeight(const cv::Mat& m, int h) {
  if (m.empty()) return cv::Mat(h, 1, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat out;
  const double s = static_cast<double>(h) / m.rows;
  cv::resize(m, out, cv::Size(), s, s, cv::INTER_AREA);
  if (out.type() != CV_8UC3) cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  return out;
}

}  // namespace

void writeTrialFigures(const std::string& dir, const TrialResult& r,
                       const std::vector<std::string>& names, const ViewRegion& region) {
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < r.steps.size() && i < static_cast<std::size_t>(r.views); ++i) {
    const TrialStep& s = r.steps[i];
    cv::Mat bars = barsPanel(s, names, r.true_object);
    const int h = bars.rows;
    std::vector<cv::Mat> parts;
    if (!s.image.empty()) parts.push_back(fitHeight(s.image, h));
    parts.push_back(fitHeight(heatmapPanel(s, region), h));
    parts.push_back(bars);
    cv::Mat fig;
    cv::hconcat(parts, fig);
    char name[32];
    std::snprintf(name, sizeof name, "view_%02zu.png", i);
    io::writeImageAtomic((std::filesystem::path(dir) / name).string(), fig);
  }
}

}  // namespace mop::active
