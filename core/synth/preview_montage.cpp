#include "synth/preview_montage.h"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/image_geometry.h"
#include "drive/annotation_store.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"

namespace digihead {

cv::Mat makePreviewMontage(const std::filesystem::path& dir, int count) {
  const Drive drive = Drive::open(dir);
  auto frames = drive.openFrames();
  const AnnotationStore truth(drive.truthDir());
  const MovementDots dots = truth.readMovement();
  const int first = frames->firstFrame(), last = frames->lastFrame();
  count = std::max(1, std::min(count, last - first + 1));
  std::vector<cv::Mat> rows;
  for (int i = 0; i < count; ++i) {
    const int f = first + static_cast<int>((static_cast<long long>(last - first) * (2 * i + 1)) / (2 * count));
    cv::Mat img = frames->read(f, FrameMode::Color);
    cv::Mat mask = truth.readMask(f, img.size());
    cv::Mat colour(img.size(), CV_8UC3);
    for (int y = 0; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x) {
        const unsigned char v = mask.at<unsigned char>(y, x);
        colour.at<cv::Vec3b>(y, x) = v == kSafe ? cv::Vec3b(220, 80, 30) : v == kUnsafe ? cv::Vec3b(40, 40, 200) : cv::Vec3b(128, 128, 128);
      }
    cv::Mat blend;
    cv::addWeighted(img, 0.35, colour, 0.65, 0, blend);
    const cv::Point2d c = imageCentre(img.size());
    for (cv::Mat* m : {&img, &blend}) {
      cv::drawMarker(*m, cv::Point(cvRound(c.x), cvRound(c.y)), cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 14, 1);
      if (const MovementDot* d = dots.find(f)) {
        cv::line(*m, cv::Point(cvRound(c.x), cvRound(c.y)), cv::Point(cvRound(d->x), cvRound(d->y)), cv::Scalar(0, 0, 255), 2);
        cv::circle(*m, cv::Point(cvRound(d->x), cvRound(d->y)), 4, cv::Scalar(0, 255, 0), cv::FILLED);
      }
      cv::putText(*m, "frame " + std::to_string(f), cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    cv::Mat row;
    cv::hconcat(img, blend, row);
    rows.push_back(row);
  }
  cv::Mat out;
  cv::vconcat(rows, out);
  return out;
}

void writePreviewMontage(const std::filesystem::path& dir, const std::filesystem::path& png, int count) {
  const cv::Mat m = makePreviewMontage(dir, count);
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", m, buf)) throw OutputError(png.string(), "PNG encoding failed");
  writeFileAtomically(png, std::span<const unsigned char>(buf.data(), buf.size()));
}

}  // namespace digihead
