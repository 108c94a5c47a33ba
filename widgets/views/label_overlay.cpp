#include "views/label_overlay.h"

#include <QColor>
#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "views/image_convert.h"
#include "views/overlay_colors.h"

namespace digihead {

namespace {
QRgb blend(QRgb under, const QColor& over, double a) {
  auto mix = [a](int u, int o) { return static_cast<int>(std::lround((1 - a) * u + a * o)); };
  return qRgb(mix(qRed(under), over.red()), mix(qGreen(under), over.green()), mix(qBlue(under), over.blue()));
}

QImage baseOf(const QImage& frame, QSize size) {
  if (frame.isNull() || frame.size() != size) {
    QImage black(size, QImage::Format_RGB32);
    black.fill(Qt::black);
    return black;
  }
  return frame.convertToFormat(QImage::Format_RGB32);
}
}  // namespace

QImage labelOverlay(const QImage& frame, const cv::Mat& labels, double opacity) {
  const double a = std::clamp(opacity, 0.0, 1.0);
  QImage out = baseOf(frame, QSize(labels.cols, labels.rows));
  for (int y = 0; y < labels.rows; ++y) {
    const uchar* l = labels.ptr<uchar>(y);
    auto* px = reinterpret_cast<QRgb*>(out.scanLine(y));
    for (int x = 0; x < labels.cols; ++x) {
      if (l[x] == 1) px[x] = blend(px[x], kSafeColor, a);
      else if (l[x] == 2) px[x] = blend(px[x], kUnsafeColor, a);
    }
  }
  return out;
}

QImage imageOverlay(const QImage& frame, const cv::Mat& bgr, double opacity) {
  const QSize size = frame.isNull() ? QSize(bgr.cols, bgr.rows) : frame.size();
  cv::Mat scaled;
  cv::resize(bgr, scaled, cv::Size(size.width(), size.height()), 0, 0, cv::INTER_NEAREST);
  const double a = std::clamp(opacity, 0.0, 1.0);
  QImage out = baseOf(frame, size);
  for (int y = 0; y < scaled.rows; ++y) {
    const cv::Vec3b* s = scaled.ptr<cv::Vec3b>(y);
    auto* px = reinterpret_cast<QRgb*>(out.scanLine(y));
    for (int x = 0; x < scaled.cols; ++x) px[x] = blend(px[x], QColor(s[x][2], s[x][1], s[x][0]), a);
  }
  return out;
}

}  // namespace digihead
