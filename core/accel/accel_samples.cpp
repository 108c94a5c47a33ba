#include "accel/accel_samples.h"

#include <filesystem>

#include "common/error.h"
#include "drive/accel_stream.h"
#include "drive/annotation_store.h"

namespace digihead {

AccelFeatureStream openAccelFeatureStream(const Drive& drive, const AccelFeatureOptions& options) {
  if (!std::filesystem::exists(drive.accelPath()))
    throw InputError(drive.accelPath().string(), "", "the drive has no accelerometer stream");
  const AccelStream accel = AccelStream::read(drive.accelPath());
  const auto frames = drive.openFrames();
  return AccelFeatureStream(accel.perFrame(frames->firstFrame(), frames->lastFrame()), options);
}

AccelSampleSet buildAccelSamples(const std::string& driveName, int frameWidth, const AccelFeatureStream& stream,
                                 const std::vector<GoldMovement>& gold) {
  AccelSampleSet s;
  s.drive = driveName;
  s.frameWidth = frameWidth;
  const auto n = static_cast<Eigen::Index>(stream.features().count());
  std::vector<const GoldMovement*> usable;
  for (const auto& g : gold) {
    if (stream.ready(g.frame)) usable.push_back(&g);
    else ++s.goldWithoutRow;
  }
  s.features.resize(static_cast<Eigen::Index>(usable.size()), n);
  s.shiftPx.resize(static_cast<Eigen::Index>(usable.size()));
  std::vector<double> row(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < usable.size(); ++i) {
    stream.row(usable[i]->frame, row);
    s.features.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Eigen::RowVectorXd>(row.data(), n);
    s.shiftPx(static_cast<Eigen::Index>(i)) = usable[i]->shiftX;
    s.frames.push_back(usable[i]->frame);
  }
  return s;
}

}  // namespace digihead
