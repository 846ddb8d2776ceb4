#pragma once
//! \file texture.hpp
//! Procedural textures: an image built from layers drawn in order (stripes, noise, rectangles,
//! ellipses, checkers, printed-text-like blocks, text, image files). Coordinates inside a
//! texture are normalised: u in [0, 1] left → right, v in [0, 1] top → bottom. Colours are RGB
//! in [0, 1]. Every random layer takes a seed.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/sim/model.hpp"

namespace mop::sim {

//! Normalised rectangle [u0, v0, u1, v1] inside a texture.
struct UvRect {
  float u0 = 0, v0 = 0, u1 = 1, v1 = 1;
};

//! Parallel stripes cycling through `colors`; angle 0 = vertical stripes (varying along u).
void drawStripes(cv::Mat& img, const std::vector<Rgb>& colors, int count, float angle_deg,
                 const UvRect& rect = {});
//! Multiplicative value noise (smooth, feature size `scale` × image width): each pixel times
//! 1 + amplitude × n with n in [-1, 1].
void drawNoise(cv::Mat& img, float amplitude, float scale, std::uint64_t seed,
               const UvRect& rect = {});
void drawRect(cv::Mat& img, const UvRect& rect, const Rgb& color);
void drawEllipse(cv::Mat& img, float cu, float cv, float ru, float rv, const Rgb& color);
void drawChecker(cv::Mat& img, int nu, int nv, const Rgb& a, const Rgb& b, const UvRect& rect = {});
//! Rows of word-like dark blocks of random lengths, like printed text seen from afar.
void drawTextBlocks(cv::Mat& img, const UvRect& rect, const Rgb& color, int lines,
                    std::uint64_t seed);
//! Real glyphs (OpenCV Hershey font); (u, v) is the left end of the baseline, `height` the cap
//! height as a fraction of the image height.
void drawText(cv::Mat& img, const std::string& text, float u, float v, float height,
              const Rgb& color, int thickness = 2);

//! Builds a texture from its JSON description (docs/formats.md, "Object sets"): either
//! {"file": ...} or {"width", "height", "background", "layers": [...]}. Files are relative to
//! `base_dir`. Errors: IoError(where, ...) naming the field; IoError(file) for unreadable images.
std::shared_ptr<Texture> textureFromJson(const Json& spec, const std::string& where,
                                         const std::string& base_dir);

//! Colour from JSON: [r, g, b] in [0, 1] or "#rrggbb".
Rgb colorFromJson(const Json& j, const std::string& where);

}  // namespace mop::sim
