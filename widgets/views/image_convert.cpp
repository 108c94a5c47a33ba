#include "views/image_convert.h"

#include <stdexcept>

namespace digihead {

QImage toQImage(const cv::Mat& mat) {
  if (mat.empty()) return {};
  if (mat.type() == CV_8UC1) {
    QImage img(mat.data, mat.cols, mat.rows, static_cast<qsizetype>(mat.step), QImage::Format_Grayscale8);
    return img.copy();
  }
  if (mat.type() == CV_8UC3) {
    QImage img(mat.data, mat.cols, mat.rows, static_cast<qsizetype>(mat.step), QImage::Format_BGR888);
    return img.copy();
  }
  throw std::invalid_argument("toQImage: only 8-bit grey or BGR images are supported");
}

}  // namespace digihead
