#include "mop/sim/texture.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mop/core/rng.hpp"

namespace mop::sim {

namespace {
cv::Scalar bgr(const Rgb& c) { return cv::Scalar(c[2] * 255.0, c[1] * 255.0, c[0] * 255.0); }

cv::Rect pixelRect(const cv::Mat& img, const UvRect& r) {
  const int x0 = static_cast<int>(std::floor(std::min(r.u0, r.u1) * img.cols));
  const int x1 = static_cast<int>(std::ceil(std::max(r.u0, r.u1) * img.cols));
  const int y0 = static_cast<int>(std::floor(std::min(r.v0, r.v1) * img.rows));
  const int y1 = static_cast<int>(std::ceil(std::max(r.v0, r.v1) * img.rows));
  return cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)) &
         cv::Rect(0, 0, img.cols, img.rows);
}
}  // namespace

void drawStripes(cv::Mat& img, const std::vector<Rgb>& colors, int count, float angle_deg,
                 const UvRect& rect) {
  if (colors.empty() || count <= 0) return;
  const cv::Rect pr = pixelRect(img, rect);
  const float a = angle_deg * static_cast<float>(CV_PI) / 180.0f;
  const float ca = std::cos(a), sa = std::sin(a);
  for (int y = pr.y; y < pr.y + pr.height; ++y)
    for (int x = pr.x; x < pr.x + pr.width; ++x) {
      const float u = (x + 0.5f - pr.x) / std::max(1, pr.width),
                  v = (y + 0.5f - pr.y) / std::max(1, pr.height);
      const float s = (u - 0.5f) * ca + (v - 0.5f) * sa + 0.5f;  // 0..1 along the stripe normal
      int k = static_cast<int>(std::floor(s * count));
      k = ((k % static_cast<int>(colors.size())) + static_cast<int>(colors.size())) %
          static_cast<int>(colors.size());
      const Rgb& c = colors[k];
      img.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uchar>(c[2] * 255), cv::saturate_cast<uchar>(c[1] * 255),
                    cv::saturate_cast<uchar>(c[0] * 255));
    }
}

void drawNoise(cv::Mat& img, float amplitude, float scale, std::uint64_t seed, const UvRect& rect) {
  const cv::Rect pr = pixelRect(img, rect);
  if (pr.area() == 0 || amplitude <= 0) return;
  const int cells_x = std::max(2, static_cast<int>(std::ceil(1.0f / std::max(scale, 1e-3f))) + 1);
  const int cells_y =
      std::max(2, static_cast<int>(std::ceil(cells_x * static_cast<float>(pr.height) / pr.width)));
  Rng rng(seed);
  cv::Mat grid(cells_y, cells_x, CV_32FC1);
  for (int y = 0; y < cells_y; ++y)
    for (int x = 0; x < cells_x; ++x) grid.at<float>(y, x) = static_cast<float>(rng.uniform(-1, 1));
  cv::Mat smooth;
  cv::resize(grid, smooth, pr.size(), 0, 0, cv::INTER_CUBIC);
  cv::Mat roi = img(pr);
  for (int y = 0; y < roi.rows; ++y)
    for (int x = 0; x < roi.cols; ++x) {
      const float f = 1.0f + amplitude * std::clamp(smooth.at<float>(y, x), -1.0f, 1.0f);
      cv::Vec3b& p = roi.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] * f);
    }
}

void drawRect(cv::Mat& img, const UvRect& rect, const Rgb& color) {
  const cv::Rect pr = pixelRect(img, rect);
  if (pr.area() > 0) img(pr).setTo(bgr(color));
}

void drawEllipse(cv::Mat& img, float cu, float cv_, float ru, float rv, const Rgb& color) {
  cv::ellipse(img,
              cv::RotatedRect(cv::Point2f(cu * img.cols, cv_ * img.rows),
                              cv::Size2f(2 * ru * img.cols, 2 * rv * img.rows), 0),
              bgr(color), cv::FILLED, cv::LINE_AA);
}

void drawChecker(cv::Mat& img, int nu, int nv, const Rgb& a, const Rgb& b, const UvRect& rect) {
  if (nu <= 0 || nv <= 0) return;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const float du = (rect.u1 - rect.u0) / nu, dv = (rect.v1 - rect.v0) / nv;
      drawRect(img,
               {rect.u0 + i * du, rect.v0 + j * dv, rect.u0 + (i + 1) * du, rect.v0 + (j + 1) * dv},
               ((i + j) % 2) ? b : a);
    }
}

void drawTextBlocks(cv::Mat& img, const UvRect& rect, const Rgb& color, int lines,
                    std::uint64_t seed) {
  if (lines <= 0) return;
  Rng rng(seed);
  const cv::Rect pr = pixelRect(img, rect);
  const float line_h = static_cast<float>(pr.height) / lines;
  const float glyph_h = std::max(1.0f, line_h * 0.55f);
  for (int l = 0; l < lines; ++l) {
    float x = static_cast<float>(pr.x);
    const float y = pr.y + l * line_h + (line_h - glyph_h) / 2;
    const float end =
        pr.x + pr.width * (l + 1 == lines ? static_cast<float>(rng.uniform(0.3, 0.9)) : 1.0f);
    while (x < end) {
      const float w = glyph_h * static_cast<float>(rng.uniform(1.0, 6.0));
      const float x1 = std::min(x + w, end);
      if (x1 - x > 0.5f)
        cv::rectangle(img, cv::Point2f(x, y), cv::Point2f(x1, y + glyph_h), bgr(color), cv::FILLED);
      x = x1 + glyph_h * 0.6f;
    }
  }
}

void drawText(cv::Mat& img, const std::string& text, float u, float v, float height,
              const Rgb& color, int thickness) {
  const int font = cv::FONT_HERSHEY_DUPLEX;
  const double unit = cv::getTextSize("H", font, 1.0, thickness, nullptr).height;
  const double scale = std::max(0.1, height * img.rows / std::max(1.0, unit));
  cv::putText(img, text, cv::Point(static_cast<int>(u * img.cols), static_cast<int>(v * img.rows)),
              font, scale, bgr(color), thickness, cv::LINE_AA);
}

Rgb colorFromJson(const Json& j, const std::string& where) {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s.size() == 7 && s[0] == '#') {
      try {
        const unsigned long v = std::stoul(s.substr(1), nullptr, 16);
        return Rgb(((v >> 16) & 255) / 255.0f, ((v >> 8) & 255) / 255.0f, (v & 255) / 255.0f);
      } catch (const std::exception&) {
      }
    }
    throw IoError(where, "colour '" + s + "' must be \"#rrggbb\" or [r, g, b] in [0, 1]");
  }
  if (!j.is_array() || j.size() != 3)
    throw IoError(where, "colour must be [r, g, b] in [0, 1] or \"#rrggbb\"");
  Rgb c;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) throw IoError(where, "colour components must be numbers");
    c[i] = j[i].get<float>();
    if (!(c[i] >= 0 && c[i] <= 1))
      throw IoError(where, "colour component " + std::to_string(c[i]) + " not in [0, 1]");
  }
  return c;
}

namespace {
UvRect rectFromJson(const Json& obj, const std::string& where) {
  if (!obj.contains("rect")) return {};
  const Json& r = obj.at("rect");
  if (!r.is_array() || r.size() != 4)
    throw IoError(where, "field 'rect': expected [u0, v0, u1, v1]");
  UvRect out;
  float* f[4] = {&out.u0, &out.v0, &out.u1, &out.v1};
  for (int i = 0; i < 4; ++i) {
    if (!r[i].is_number()) throw IoError(where, "field 'rect': expected numbers");
    *f[i] = r[i].get<float>();
  }
  return out;
}

cv::Mat readImage(const std::string& file, const std::string& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw IoError(file, "texture file not found (" + where + ")");
  cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  if (img.empty()) throw IoError(file, "cannot decode texture image (" + where + ")");
  return img;
}

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() || base_dir.empty() ? file
                                             : (std::filesystem::path(base_dir) / p).string();
}
}  // namespace

std::shared_ptr<Texture> textureFromJson(const Json& spec, const std::string& where,
                                         const std::string& base_dir) {
  auto tex = std::make_shared<Texture>();
  if (!spec.is_object()) throw IoError(where, "texture must be a JSON object");
  if (spec.contains("file")) {
    rejectUnknownFields(spec, {"file", "repeat"}, where);
    tex->image = readImage(resolve(base_dir, requireJson<std::string>(spec, "file", where)),
                           where + ".file");
    tex->repeat = spec.value("repeat", true);
    return tex;
  }
  rejectUnknownFields(spec, {"width", "height", "background", "layers", "repeat"}, where);
  const int w = spec.value("width", 256), h = spec.value("height", 256);
  if (w < 1 || h < 1 || w > 8192 || h > 8192)
    throw IoError(
        where, "texture size " + std::to_string(w) + "x" + std::to_string(h) + " not in 1..8192");
  const Rgb bg = spec.contains("background")
                     ? colorFromJson(spec["background"], where + ".background")
                     : Rgb(1, 1, 1);
  tex->image = cv::Mat(h, w, CV_8UC3, bgr(bg));
  tex->repeat = spec.value("repeat", true);
  if (!spec.contains("layers")) return tex;
  const Json& layers = spec["layers"];
  if (!layers.is_array()) throw IoError(where, "field 'layers': expected an array");
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Json& L = layers[i];
    const std::string lw = where + ".layers[" + std::to_string(i) + "]";
    const std::string type = requireJson<std::string>(L, "type", lw);
    auto colors = [&](const char* key) {
      std::vector<Rgb> cs;
      const Json& a = L.at(key);
      if (!a.is_array() || a.empty())
        throw IoError(lw, std::string("field '") + key + "': expected a list of colours");
      for (std::size_t k = 0; k < a.size(); ++k) cs.push_back(colorFromJson(a[k], lw + "." + key));
      return cs;
    };
    auto seed = [&]() { return L.value("seed", static_cast<std::uint64_t>(i + 1)); };
    try {
      if (type == "stripes") {
        rejectUnknownFields(L, {"type", "colors", "count", "angle_deg", "rect"}, lw);
        if (!L.contains("colors")) throw IoError(lw, "missing field 'colors'");
        drawStripes(tex->image, colors("colors"), L.value("count", 6), L.value("angle_deg", 0.0f),
                    rectFromJson(L, lw));
      } else if (type == "noise") {
        rejectUnknownFields(L, {"type", "amplitude", "scale", "seed", "rect"}, lw);
        drawNoise(tex->image, L.value("amplitude", 0.15f), L.value("scale", 0.1f), seed(),
                  rectFromJson(L, lw));
      } else if (type == "rect") {
        rejectUnknownFields(L, {"type", "rect", "color"}, lw);
        drawRect(tex->image, rectFromJson(L, lw), colorFromJson(L.at("color"), lw + ".color"));
      } else if (type == "ellipse") {
        rejectUnknownFields(L, {"type", "center", "radii", "color"}, lw);
        const auto c = requireJson<std::vector<float>>(L, "center", lw);
        const auto r = requireJson<std::vector<float>>(L, "radii", lw);
        if (c.size() != 2 || r.size() != 2)
          throw IoError(lw, "fields 'center' and 'radii' need 2 numbers each");
        drawEllipse(tex->image, c[0], c[1], r[0], r[1],
                    colorFromJson(L.at("color"), lw + ".color"));
      } else if (type == "checker") {
        rejectUnknownFields(L, {"type", "count", "colors", "rect"}, lw);
        const auto n = requireJson<std::vector<int>>(L, "count", lw);
        if (n.size() != 2) throw IoError(lw, "field 'count': expected [nu, nv]");
        const auto cs = colors("colors");
        drawChecker(tex->image, n[0], n[1], cs[0], cs.size() > 1 ? cs[1] : Rgb(0, 0, 0),
                    rectFromJson(L, lw));
      } else if (type == "text_blocks") {
        rejectUnknownFields(L, {"type", "rect", "color", "lines", "seed"}, lw);
        drawTextBlocks(
            tex->image, rectFromJson(L, lw),
            L.contains("color") ? colorFromJson(L["color"], lw + ".color") : Rgb(0.1f, 0.1f, 0.1f),
            L.value("lines", 5), seed());
      } else if (type == "text") {
        rejectUnknownFields(L, {"type", "text", "position", "height", "color", "thickness"}, lw);
        const auto p = requireJson<std::vector<float>>(L, "position", lw);
        if (p.size() != 2) throw IoError(lw, "field 'position': expected [u, v]");
        drawText(tex->image, requireJson<std::string>(L, "text", lw), p[0], p[1],
                 L.value("height", 0.1f),
                 L.contains("color") ? colorFromJson(L["color"], lw + ".color") : Rgb(0, 0, 0),
                 L.value("thickness", 2));
      } else if (type == "image") {
        rejectUnknownFields(L, {"type", "file", "rect"}, lw);
        const cv::Mat img =
            readImage(resolve(base_dir, requireJson<std::string>(L, "file", lw)), lw + ".file");
        const cv::Rect pr = pixelRect(tex->image, rectFromJson(L, lw));
        if (pr.area() > 0) cv::resize(img, tex->image(pr), pr.size(), 0, 0, cv::INTER_AREA);
      } else {
        throw IoError(
            lw,
            "unknown layer type '" + type +
                "' (expected stripes, noise, rect, ellipse, checker, text_blocks, text, image)");
      }
    } catch (const nlohmann::json::exception& e) {
      throw IoError(lw, std::string("bad layer field: ") + e.what());
    }
  }
  return tex;
}

}  // namespace mop::sim
