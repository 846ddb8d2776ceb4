#pragma once
// SURF's integral image and Hessian response layers (surf.cpp), in a header so tests can check
// the fast paths against the straightforward box sums: computeLayer reads each of its eight boxes
// through corner pointers shared by a row of samples (contiguous at step 1, so the loop
// vectorises), and subsampleLayer takes a filter size shared by two octaves from the finer one.

#include <algorithm>
#include <cstddef>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace mop::features::detail {

constexpr float kInv255 = 1.0f / 255.0f;

// Integral image (rows+1 × cols+1, CV_32S) with box sums.
struct Integral {
  cv::Mat sum;
  const int* data = nullptr;
  int stride = 0;             // ints per row
  int width = 0, height = 0;  // of the image

  explicit Integral(const cv::Mat& gray) {
    cv::integral(gray, sum, CV_32S);
    data = sum.ptr<int>(0);
    stride = static_cast<int>(sum.step1());
    width = gray.cols;
    height = gray.rows;
  }
  // Sum over rows [r0, r1), cols [c0, c1) (no bounds check).
  int box(int r0, int c0, int r1, int c1) const {
    return data[r1 * stride + c1] - data[r0 * stride + c1] - data[r1 * stride + c0] +
           data[r0 * stride + c0];
  }
  // The four corners of box(r0, c0, r1, c1); sum(x) is the box shifted right by x columns.
  struct Corners {
    const int *a, *b, *c, *d;
    int sum(int x) const { return a[x] - b[x] - c[x] + d[x]; }
  };
  Corners corners(int r0, int c0, int r1, int c1) const {
    return {data + r1 * stride + c1, data + r0 * stride + c1, data + r1 * stride + c0,
            data + r0 * stride + c0};
  }
  // Same, with the rectangle clipped to the image.
  int boxClipped(int r0, int c0, int r1, int c1) const {
    r0 = std::clamp(r0, 0, height);
    r1 = std::clamp(r1, 0, height);
    c0 = std::clamp(c0, 0, width);
    c1 = std::clamp(c1, 0, width);
    if (r1 <= r0 || c1 <= c0) return 0;
    return box(r0, c0, r1, c1);
  }
  // Haar wavelet responses of side `k` (even) centred at pixel (x, y): right − left, bottom − top.
  void haar(int x, int y, int k, float& dx, float& dy) const {
    const int h = k / 2;
    if (x - h >= 0 && y - h >= 0 && x + h <= width && y + h <= height) {
      dx = static_cast<float>(box(y - h, x, y + h, x + h) - box(y - h, x - h, y + h, x));
      dy = static_cast<float>(box(y, x - h, y + h, x + h) - box(y - h, x - h, y, x + h));
    } else {
      dx = static_cast<float>(boxClipped(y - h, x, y + h, x + h) -
                              boxClipped(y - h, x - h, y + h, x));
      dy = static_cast<float>(boxClipped(y, x - h, y + h, x + h) -
                              boxClipped(y - h, x - h, y, x + h));
    }
  }
};

// One response map: det(H) sampled every `step` px for filter size `L`; 0 where it does not fit.
struct Layer {
  int L = 0, step = 1, nx = 0, ny = 0;
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;  // valid sample range (inclusive)
  std::vector<float> det;
  std::vector<signed char> lap;  // sign of the trace
  float at(int sx, int sy) const { return det[static_cast<std::size_t>(sy) * nx + sx]; }
};

// The layer's size and valid sample range for its L and step, all responses 0; false when the
// filter fits nowhere.
inline bool prepareLayer(const Integral& I, Layer& layer) {
  const int b = (layer.L - 1) / 2, step = layer.step;
  layer.nx = (I.width + step - 1) / step;
  layer.ny = (I.height + step - 1) / step;
  layer.det.assign(static_cast<std::size_t>(layer.nx) * layer.ny, 0.f);
  layer.lap.assign(layer.det.size(), 0);
  layer.x0 = (b + step - 1) / step;
  layer.y0 = layer.x0;
  layer.x1 = (I.width - 1 - b) / step;
  layer.y1 = (I.height - 1 - b) / step;
  if (I.width - 1 - b < 0 || I.height - 1 - b < 0) {
    layer.x1 = layer.x0 - 1;
    layer.y1 = layer.y0 - 1;
    return false;
  }
  return true;
}

// The same filter size at twice the step: every other sample of `fine` (a sample is valid at
// the coarse step exactly when the fine sample at the same pixel is), so it equals computeLayer.
inline void subsampleLayer(const Integral& I, const Layer& fine, Layer& coarse) {
  coarse.L = fine.L;
  coarse.step = 2 * fine.step;
  if (!prepareLayer(I, coarse)) return;
  for (int sy = coarse.y0; sy <= coarse.y1; ++sy) {
    const std::size_t o = static_cast<std::size_t>(sy) * coarse.nx;
    const std::size_t f = static_cast<std::size_t>(2 * sy) * fine.nx;
    for (int sx = coarse.x0; sx <= coarse.x1; ++sx) {
      coarse.det[o + sx] = fine.det[f + 2 * sx];
      coarse.lap[o + sx] = fine.lap[f + 2 * sx];
    }
  }
}

inline void computeLayer(const Integral& I, Layer& layer) {
  const int L = layer.L, l = L / 3, b = (L - 1) / 2, step = layer.step;
  if (!prepareLayer(I, layer)) return;
  // Bay eq. (4): box responses normalised by the filter area, intensities in [0, 1].
  const float norm = kInv255 / static_cast<float>(L * L);
  const int m = (l - 1) / 2;  // half height of the middle lobe
  const int c_first = layer.x0 * step, n = layer.x1 - layer.x0 + 1;
  std::vector<float> trace(static_cast<std::size_t>(std::max(n, 0)));  // fxx + fyy of a row
  for (int sy = layer.y0; sy <= layer.y1; ++sy) {
    const int r = sy * step;
    float* out = &layer.det[static_cast<std::size_t>(sy) * layer.nx + layer.x0];
    signed char* lap = &layer.lap[static_cast<std::size_t>(sy) * layer.nx + layer.x0];
    // The eight boxes of the row's first sample (rows and columns relative to its centre,
    // r, c_first); sample i reads each at column offset i·step.
    // D_yy: lobes stacked along y, each l rows × (2l − 1) columns; weights +1 −2 +1.
    const Integral::Corners yy_all = I.corners(r - b, c_first - l + 1, r + b + 1, c_first + l);
    const Integral::Corners yy_mid = I.corners(r - m, c_first - l + 1, r + m + 1, c_first + l);
    // D_xx: the transpose.
    const Integral::Corners xx_all = I.corners(r - l + 1, c_first - b, r + l, c_first + b + 1);
    const Integral::Corners xx_mid = I.corners(r - l + 1, c_first - m, r + l, c_first + m + 1);
    // D_xy: four l × l quadrants around the centre pixel's row and column.
    const Integral::Corners q0 = I.corners(r - l, c_first - l, r, c_first);
    const Integral::Corners q1 = I.corners(r + 1, c_first + 1, r + l + 1, c_first + l + 1);
    const Integral::Corners q2 = I.corners(r - l, c_first + 1, r, c_first + l + 1);
    const Integral::Corners q3 = I.corners(r + 1, c_first - l, r + l + 1, c_first);
    // The trace goes to a float row first: a loop that also stored the 1-byte signs did not
    // vectorise (GCC 12: no vector type for the mixed 4- and 1-byte stores).
    const auto sample = [&](int x, int i) {  // x = column offset of sample i
      const int dyy = yy_all.sum(x) - 3 * yy_mid.sum(x);
      const int dxx = xx_all.sum(x) - 3 * xx_mid.sum(x);
      const int dxy = q0.sum(x) + q1.sum(x) - q2.sum(x) - q3.sum(x);
      const float fxx = dxx * norm, fyy = dyy * norm, fxy = dxy * norm;
      out[i] = fxx * fyy - 0.81f * fxy * fxy;  // Bay eq. (3) with w = 0.9
      trace[static_cast<std::size_t>(i)] = fxx + fyy;
    };
    if (step == 1)  // contiguous columns: the loop vectorises
      for (int i = 0; i < n; ++i) sample(i, i);
    else
      for (int i = 0; i < n; ++i) sample(i * step, i);
    for (int i = 0; i < n; ++i) lap[i] = trace[static_cast<std::size_t>(i)] >= 0 ? 1 : -1;
  }
}

}  // namespace mop::features::detail
