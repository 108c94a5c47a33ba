#include "drive/drive_summary.h"

#include <filesystem>
#include <sstream>

#include "drive/accel_stream.h"
#include "drive/annotation_store.h"

namespace fs = std::filesystem;

namespace digihead {

DriveSummary summariseDrive(const Drive& drive) {
  DriveSummary s;
  s.name = drive.name();
  s.storage = drive.video().empty() ? "images" : "video";
  s.fps = drive.fps();
  s.movementLag = drive.movementLag();
  auto frames = drive.openFrames();
  s.width = frames->frameSize().width;
  s.height = frames->frameSize().height;
  s.color = frames->isColor();
  s.frames = frames->frameCount();
  s.firstFrame = frames->firstFrame();
  s.lastFrame = frames->lastFrame();
  s.missingFrames = frames->missingFrames();

  std::error_code ec;
  if (fs::exists(drive.accelPath(), ec)) {
    const AccelStream accel = AccelStream::read(drive.accelPath());
    const PerFrameAccel pf = accel.perFrame(s.firstFrame, s.lastFrame);
    s.accelSamples = accel.samples().size();
    s.accelFramesCovered = pf.covered();
    s.accelFramesOwnSample = pf.withOwnSample();
  }
  const AnnotationStore hand(drive.annotationsDir());
  s.movementAnnotations = hand.readMovement(frames->frameSize()).size();
  s.regionAnnotations = hand.maskFrames().size();
  if (fs::is_directory(drive.truthDir(), ec)) {
    const AnnotationStore truth(drive.truthDir());
    s.hasTruth = true;
    s.truthMovement = truth.readMovement().size();
    s.truthRegions = truth.maskFrames().size();
  }
  return s;
}

nlohmann::json DriveSummary::toJson() const {
  const std::size_t range = lastFrame >= firstFrame ? static_cast<std::size_t>(lastFrame - firstFrame + 1) : 0;
  nlohmann::json j{{"name", name},
                   {"storage", storage},
                   {"fps", fps},
                   {"movement_lag", movementLag},
                   {"width", width},
                   {"height", height},
                   {"color", color},
                   {"frames", frames},
                   {"first_frame", firstFrame},
                   {"last_frame", lastFrame},
                   {"missing_frames", missingFrames},
                   {"accel_samples", accelSamples},
                   {"accel_frames_covered", accelFramesCovered},
                   {"accel_frames_own_sample", accelFramesOwnSample},
                   {"accel_coverage", range ? static_cast<double>(accelFramesCovered) / static_cast<double>(range) : 0.0},
                   {"movement_annotations", movementAnnotations},
                   {"region_annotations", regionAnnotations},
                   {"has_truth", hasTruth}};
  if (hasTruth) {
    j["truth_movement"] = truthMovement;
    j["truth_regions"] = truthRegions;
  }
  return j;
}

std::string DriveSummary::toText() const {
  std::ostringstream o;
  const std::size_t range = lastFrame >= firstFrame ? static_cast<std::size_t>(lastFrame - firstFrame + 1) : 0;
  o << "drive        " << name << " (" << storage << ")\n";
  o << "frames       " << frames << " (" << firstFrame << " .. " << lastFrame << ")";
  if (!missingFrames.empty()) {
    o << ", " << missingFrames.size() << " missing:";
    for (std::size_t i = 0; i < missingFrames.size() && i < 10; ++i) o << ' ' << missingFrames[i];
    if (missingFrames.size() > 10) o << " ...";
  }
  o << "\nsize         " << width << "x" << height << (color ? " colour" : " greyscale") << "\n";
  o << "fps          " << fps << ", movement lag " << movementLag << " frames\n";
  o << "accelerometer ";
  if (accelSamples == 0) o << "none\n";
  else
    o << accelSamples << " samples; " << accelFramesOwnSample << " frames with their own sample, " << accelFramesCovered << " of "
      << range << " covered after gap filling\n";
  o << "annotations  " << movementAnnotations << " movement dots, " << regionAnnotations << " region masks\n";
  if (hasTruth) o << "truth        " << truthMovement << " movement dots, " << truthRegions << " region masks\n";
  return o.str();
}

}  // namespace digihead
