#include "mop/segment/graph_cut.hpp"

#include <maxflow.h>

#include <cmath>
#include <string>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::segment {

namespace {

using Graph = maxflow::Graph_FFF;

// libmaxflow calls exit(1) on allocation failure unless given an error function; ours throws.
void maxflowError(const char* msg) {
  throw Error(std::string("libmaxflow: ") + (msg ? msg : "error"));
}

struct Dir {
  int dx, dy;
};
constexpr Dir kDirs[4] = {{1, 0}, {0, 1}, {1, 1}, {-1, 1}};

const cv::Mat& dirMap(const PairwiseWeights& w, int d) {
  switch (d) {
    case 0:
      return w.right;
    case 1:
      return w.down;
    case 2:
      return w.down_right;
    default:
      return w.down_left;
  }
}

int directionCount(const PairwiseWeights& w) {
  return w.connectivity() == Connectivity::k8 ? 4 : 2;
}

void checkInputs(const cv::Mat& cost_object, const cv::Mat& cost_background,
                 const PairwiseWeights& weights, const char* where) {
  const std::string w = where;
  if (cost_object.empty() || cost_object.type() != CV_32FC1)
    throw DataError(w + ": cost_object must be a non-empty CV_32FC1 map");
  if (cost_background.type() != CV_32FC1 || cost_background.size() != cost_object.size())
    throw DataError(w + ": cost_background must be CV_32FC1 of the size of cost_object");
  if (!cv::checkRange(cost_object) || !cv::checkRange(cost_background))
    throw DataError(w + ": unary costs must be finite");
  const bool eight = !weights.down_right.empty() || !weights.down_left.empty();
  const int nd = eight ? 4 : 2;
  for (int d = 0; d < nd; ++d) {
    const cv::Mat& m = dirMap(weights, d);
    if (m.type() != CV_32FC1 || m.size() != cost_object.size())
      throw DataError(w + ": pairwise weight map " + std::to_string(d) +
                      " must be CV_32FC1 of the grid size");
    double mn = 0;
    cv::minMaxLoc(m, &mn);
    if (!cv::checkRange(m) || mn < 0)
      throw DataError(w + ": pairwise weights must be finite and >= 0 (got min " +
                      std::to_string(mn) + ")");
  }
}

}  // namespace

PairwiseWeights contrastWeights(const cv::Mat& image, double lambda, Connectivity connectivity) {
  requireField(std::isfinite(lambda) && lambda >= 0, "contrastWeights lambda", lambda,
               "must be >= 0");
  if (image.empty() || (image.type() != CV_32FC3 && image.type() != CV_32FC1))
    throw DataError("contrastWeights: image must be a non-empty CV_32FC3 or CV_32FC1 image");
  const int W = image.cols, H = image.rows, C = image.channels();
  const int nd = connectivity == Connectivity::k8 ? 4 : 2;
  PairwiseWeights out;
  cv::Mat* maps[4] = {&out.right, &out.down, &out.down_right, &out.down_left};
  for (int d = 0; d < nd; ++d) *maps[d] = cv::Mat::zeros(H, W, CV_32F);

  // Squared colour differences per direction; their mean gives β.
  double sum = 0;
  std::size_t count = 0;
  for (int d = 0; d < nd; ++d) {
    const Dir dir = kDirs[d];
    for (int y = 0; y + dir.dy < H; ++y) {
      const float* a = image.ptr<float>(y);
      const float* b = image.ptr<float>(y + dir.dy);
      float* o = maps[d]->ptr<float>(y);
      const int x0 = std::max(0, -dir.dx), x1 = std::min(W, W - dir.dx);
      for (int x = x0; x < x1; ++x) {
        const float* pa = a + x * C;
        const float* pb = b + (x + dir.dx) * C;
        float s = 0;
        for (int c = 0; c < C; ++c) {
          const float t = pa[c] - pb[c];
          s += t * t;
        }
        o[x] = s;
        sum += s;
      }
      count += static_cast<std::size_t>(std::max(0, x1 - x0));
    }
  }
  const double mean = count ? sum / double(count) : 0.0;
  const double beta = mean > 0 ? 1.0 / (2.0 * mean) : 0.0;
  for (int d = 0; d < nd; ++d) {
    const double scale = lambda / ((kDirs[d].dx != 0 && kDirs[d].dy != 0) ? std::sqrt(2.0) : 1.0);
    cv::Mat& m = *maps[d];
    // w = λ/‖p−q‖ · exp(−β ‖ΔI‖²); out-of-grid entries stay whatever, they are ignored.
    m.convertTo(m, CV_32F, -beta);
    cv::exp(m, m);
    m *= scale;
  }
  return out;
}

GraphCutResult graphCut(const cv::Mat& cost_object, const cv::Mat& cost_background,
                        const PairwiseWeights& weights) {
  checkInputs(cost_object, cost_background, weights, "graphCut");
  const int W = cost_object.cols, H = cost_object.rows;
  const int nd = directionCount(weights);
  const int n = W * H;
  Graph g(n, n * nd, maxflowError);
  g.add_node(n);
  for (int y = 0; y < H; ++y) {
    const float* co = cost_object.ptr<float>(y);
    const float* cb = cost_background.ptr<float>(y);
    for (int x = 0; x < W; ++x) {
      // Source = object. A node on the sink side (background) cuts its source link, so the
      // source capacity is the cost of labelling it background, and vice versa.
      g.add_tweights(y * W + x, cb[x], co[x]);
    }
  }
  for (int d = 0; d < nd; ++d) {
    const Dir dir = kDirs[d];
    const cv::Mat& m = dirMap(weights, d);
    for (int y = 0; y + dir.dy < H; ++y) {
      const float* w = m.ptr<float>(y);
      const int x0 = std::max(0, -dir.dx), x1 = std::min(W, W - dir.dx);
      for (int x = x0; x < x1; ++x) {
        if (w[x] > 0) g.add_edge(y * W + x, (y + dir.dy) * W + x + dir.dx, w[x], w[x]);
      }
    }
  }
  GraphCutResult r;
  r.flow = g.maxflow();
  r.labels.create(H, W, CV_8U);
  for (int y = 0; y < H; ++y) {
    std::uint8_t* l = r.labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; ++x)
      l[x] = g.what_segment(y * W + x, Graph::SINK) == Graph::SOURCE ? 1 : 0;
  }
  r.energy = labelingEnergy(r.labels, cost_object, cost_background, weights);
  return r;
}

GraphCutResult graphCut(const cv::Mat& cost_object, const cv::Mat& cost_background,
                        const PairwiseWeights& weights, const cv::Mat& fixed_labels,
                        const cv::Mat& free) {
  checkInputs(cost_object, cost_background, weights, "graphCut");
  if (fixed_labels.type() != CV_8UC1 || fixed_labels.size() != cost_object.size() ||
      free.type() != CV_8UC1 || free.size() != cost_object.size())
    throw DataError("graphCut: fixed_labels and free must be CV_8UC1 of the grid size");
  const int W = cost_object.cols, H = cost_object.rows;
  const int nd = directionCount(weights);
  // Node ids of the free pixels.
  cv::Mat id(H, W, CV_32S, cv::Scalar(-1));
  int n = 0;
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* f = free.ptr<std::uint8_t>(y);
    int* i = id.ptr<int>(y);
    for (int x = 0; x < W; ++x)
      if (f[x]) i[x] = n++;
  }
  GraphCutResult r;
  r.labels = fixed_labels.clone();
  for (int y = 0; y < H; ++y) {
    std::uint8_t* l = r.labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; ++x) l[x] = l[x] ? 1 : 0;
  }
  if (n == 0) {
    r.energy = labelingEnergy(r.labels, cost_object, cost_background, weights);
    return r;
  }
  Graph g(n, n * nd, maxflowError);
  g.add_node(n);
  for (int y = 0; y < H; ++y) {
    const float* co = cost_object.ptr<float>(y);
    const float* cb = cost_background.ptr<float>(y);
    const int* i = id.ptr<int>(y);
    for (int x = 0; x < W; ++x)
      if (i[x] >= 0) g.add_tweights(i[x], cb[x], co[x]);
  }
  for (int d = 0; d < nd; ++d) {
    const Dir dir = kDirs[d];
    const cv::Mat& m = dirMap(weights, d);
    for (int y = 0; y + dir.dy < H; ++y) {
      const float* w = m.ptr<float>(y);
      const int* ia = id.ptr<int>(y);
      const int* ib = id.ptr<int>(y + dir.dy);
      const std::uint8_t* la = r.labels.ptr<std::uint8_t>(y);
      const std::uint8_t* lb = r.labels.ptr<std::uint8_t>(y + dir.dy);
      const int x0 = std::max(0, -dir.dx), x1 = std::min(W, W - dir.dx);
      for (int x = x0; x < x1; ++x) {
        if (!(w[x] > 0)) continue;
        const int a = ia[x], b = ib[x + dir.dx];
        if (a >= 0 && b >= 0) {
          g.add_edge(a, b, w[x], w[x]);
        } else if (a >= 0) {
          // Neighbour fixed: disagreeing with it costs w, a terminal term of the free node.
          if (lb[x + dir.dx])
            g.add_tweights(a, w[x], 0);
          else
            g.add_tweights(a, 0, w[x]);
        } else if (b >= 0) {
          if (la[x])
            g.add_tweights(b, w[x], 0);
          else
            g.add_tweights(b, 0, w[x]);
        }
      }
    }
  }
  r.flow = g.maxflow();
  for (int y = 0; y < H; ++y) {
    std::uint8_t* l = r.labels.ptr<std::uint8_t>(y);
    const int* i = id.ptr<int>(y);
    for (int x = 0; x < W; ++x)
      if (i[x] >= 0) l[x] = g.what_segment(i[x], Graph::SINK) == Graph::SOURCE ? 1 : 0;
  }
  r.energy = labelingEnergy(r.labels, cost_object, cost_background, weights);
  return r;
}

double labelingEnergy(const cv::Mat& labels, const cv::Mat& cost_object,
                      const cv::Mat& cost_background, const PairwiseWeights& weights) {
  checkInputs(cost_object, cost_background, weights, "labelingEnergy");
  if (labels.type() != CV_8UC1 || labels.size() != cost_object.size())
    throw DataError("labelingEnergy: labels must be CV_8UC1 of the grid size");
  const int W = labels.cols, H = labels.rows;
  double e = 0;
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* l = labels.ptr<std::uint8_t>(y);
    const float* co = cost_object.ptr<float>(y);
    const float* cb = cost_background.ptr<float>(y);
    for (int x = 0; x < W; ++x) e += l[x] ? co[x] : cb[x];
  }
  const int nd = directionCount(weights);
  for (int d = 0; d < nd; ++d) {
    const Dir dir = kDirs[d];
    const cv::Mat& m = dirMap(weights, d);
    for (int y = 0; y + dir.dy < H; ++y) {
      const std::uint8_t* la = labels.ptr<std::uint8_t>(y);
      const std::uint8_t* lb = labels.ptr<std::uint8_t>(y + dir.dy);
      const float* w = m.ptr<float>(y);
      const int x0 = std::max(0, -dir.dx), x1 = std::min(W, W - dir.dx);
      for (int x = x0; x < x1; ++x)
        if ((la[x] != 0) != (lb[x + dir.dx] != 0)) e += w[x];
    }
  }
  return e;
}

}  // namespace mop::segment
