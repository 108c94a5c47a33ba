#include "appearance/block_labels.h"

#include <stdexcept>

#include "drive/annotation_store.h"
#include "pgrid/probability_grid.h"

namespace digihead {

BlockLabelCounts BlockLabelCounts::of(const cv::Mat& mask, int block, cv::Rect clip) {
  validateRegionMask(mask, "mask");
  if (block < 1) throw std::invalid_argument("block size must be positive");
  const CellLayout layout{mask.size(), block};
  const cv::Rect frame(0, 0, mask.cols, mask.rows);
  clip = clip.area() == 0 ? frame : (clip & frame);
  BlockLabelCounts c;
  c.safe = cv::Mat::zeros(layout.rows(), layout.cols(), CV_32SC1);
  c.unsafe = cv::Mat::zeros(layout.rows(), layout.cols(), CV_32SC1);
  for (int y = clip.y; y < clip.y + clip.height; ++y) {
    const unsigned char* m = mask.ptr<unsigned char>(y);
    int* s = c.safe.ptr<int>(y / block);
    int* u = c.unsafe.ptr<int>(y / block);
    for (int x = clip.x; x < clip.x + clip.width; ++x) {
      if (m[x] == kSafe) ++s[x / block];
      else if (m[x] == kUnsafe) ++u[x / block];
    }
  }
  return c;
}

cv::Mat blockTrainingLabels(const cv::Mat& mask, int block) {
  const BlockLabelCounts c = BlockLabelCounts::of(mask, block);
  const CellLayout layout{mask.size(), block};
  cv::Mat out(layout.rows(), layout.cols(), CV_8UC1, cv::Scalar(kUnannotated));
  for (int by = 0; by < layout.rows(); ++by)
    for (int bx = 0; bx < layout.cols(); ++bx) {
      const int s = c.safe.at<int>(by, bx), u = c.unsafe.at<int>(by, bx), painted = s + u;
      const int area = layout.rect(bx, by).area();
      if (painted == 0 || 2 * painted < area) continue;
      if (10 * s >= 9 * painted) out.at<unsigned char>(by, bx) = kSafe;
      else if (10 * u >= 9 * painted) out.at<unsigned char>(by, bx) = kUnsafe;
    }
  return out;
}

}  // namespace digihead
