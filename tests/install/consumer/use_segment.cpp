// mop::segment: with no pairwise weights the graph cut labels each pixel by its cheaper cost.
#include <cstdio>
#include <opencv2/core.hpp>

#include "mop/segment/graph_cut.hpp"

int main() {
  cv::Mat obj(4, 6, CV_32F), bg(4, 6, CV_32F);
  cv::randu(obj, 0, 1);
  cv::randu(bg, 0, 1);
  mop::segment::PairwiseWeights w;
  w.right = cv::Mat::zeros(4, 6, CV_32F);
  w.down = cv::Mat::zeros(4, 6, CV_32F);
  const auto r = mop::segment::graphCut(obj, bg, w);
  int wrong = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      wrong += (r.labels.at<uchar>(y, x) == 1) != (obj.at<float>(y, x) < bg.at<float>(y, x));
  std::printf("segment: %d of 24 pixels disagree with the per-pixel minimum\n", wrong);
  return wrong == 0 ? 0 : 1;
}
