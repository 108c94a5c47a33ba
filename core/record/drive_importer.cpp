#include "record/drive_importer.h"

#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <tbb/parallel_for.h>

#include "common/error.h"
#include "drive/accel_stream.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "record/frame_writer.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {

/// Puts the video into the drive without re-encoding: a hard link when the
/// drive is on the same file system, else a copy (written under a temporary
/// name and renamed, so a half-copied video never carries the final name).
void placeVideo(const fs::path& from, const fs::path& to, bool symlink) {
  std::error_code ec;
  if (symlink) {
    fs::create_symlink(fs::absolute(from), to, ec);
    if (ec) throw OutputError(to.string(), "cannot create a symbolic link: " + ec.message());
    return;
  }
  fs::create_hard_link(from, to, ec);
  if (!ec) return;
  const fs::path tmp = to.parent_path() / ("." + to.filename().string() + ".part");
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OutputError(to.string(), "cannot copy the video: " + ec.message());
  }
  fs::rename(tmp, to, ec);
  if (ec) throw OutputError(to.string(), "cannot rename the copied video: " + ec.message());
}

std::size_t extractFrames(cv::VideoCapture& cap, const fs::path& driveDir, int quality, std::size_t expected,
                          const JobControl& control) {
  std::error_code ec;
  fs::create_directories(driveDir / "frames", ec);
  if (ec) throw OutputError((driveDir / "frames").string(), "cannot create the folder: " + ec.message());
  // Decoding is sequential; encoding and writing a batch runs in parallel.
  constexpr std::size_t kBatch = 16;
  std::size_t done = 0;
  std::vector<cv::Mat> batch;
  bool more = true;
  while (more) {
    if (control.stopRequested()) throw JobCancelled{};
    batch.clear();
    while (batch.size() < kBatch) {
      cv::Mat m;
      if (!cap.read(m) || m.empty()) {
        more = false;
        break;
      }
      batch.push_back(std::move(m));
    }
    tbb::parallel_for(std::size_t(0), batch.size(), [&](std::size_t i) {
      std::vector<unsigned char> bytes;
      const fs::path file = driveDir / "frames" / FrameWriter::jpegName(static_cast<int>(done + i));
      if (!cv::imencode(".jpg", batch[i], bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
        throw OutputError(file.string(), "JPEG encoding failed");
      writeFileAtomically(file, bytes);
    });
    done += batch.size();
    control.report(done, std::max(expected, done));
  }
  return done;
}

}  // namespace

nlohmann::json ImportResult::toJson() const {
  nlohmann::json j{{"frames", frames}, {"fps", fps}, {"storage", storage}};
  if (logSamples > 0) {
    j["imu"] = {{"layout", log.layout},
                {"time_column", log.timeColumn},
                {"time_unit", log.timeUnit},
                {"axis_columns", log.axisColumns},
                {"in_g", log.inG},
                {"samples", logSamples},
                {"samples_written", samplesWritten},
                {"samples_before_video", samplesBeforeVideo},
                {"samples_after_video", samplesAfterVideo},
                {"lateral_axis", lateral.name()},
                {"lateral_axis_estimated", lateral.estimated},
                {"gravity_axis", lateral.gravityAxis < 0 ? std::string("none") : std::string(1, static_cast<char>('x' + lateral.gravityAxis))},
                {"turn_variance", lateral.turnVariance}};
  }
  return j;
}

ImportResult importDrive(const ImportParams& p, const JobControl& control) {
  std::error_code ec;
  if (fs::exists(p.out, ec) && !(fs::is_directory(p.out, ec) && fs::is_empty(p.out, ec)))
    throw OutputError(p.out.string(), "already exists and is not an empty folder");
  if (!fs::is_regular_file(p.video, ec)) throw InputError(p.video.string(), "", "video file does not exist");

  ImportResult r;
  // Read and check the log before writing anything: a malformed log leaves no half drive.
  if (!p.imu.empty()) {
    r.log = SensorLog::read(p.imu, p.imuParams);
    try {
      r.lateral = chooseLateralAxis(r.log, p.lateralAxis);
    } catch (const std::invalid_argument& e) {
      throw InputError(p.imu.string(), "", e.what());
    }
    r.logSamples = r.log.size();
  }

  cv::VideoCapture cap(p.video.string(), cv::CAP_FFMPEG);
  if (!cap.isOpened()) cap.open(p.video.string(), cv::CAP_ANY);
  if (!cap.isOpened()) throw InputError(p.video.string(), "", "cannot open the video");
  r.fps = p.fps > 0 ? p.fps : cap.get(cv::CAP_PROP_FPS);
  if (!(r.fps > 0 && r.fps <= 1000))
    throw InputError(p.video.string(), "", "the video does not state a frame rate; give one (--fps)");
  const double countProp = cap.get(cv::CAP_PROP_FRAME_COUNT);

  fs::create_directories(p.out, ec);
  if (ec) throw OutputError(p.out.string(), "cannot create the folder: " + ec.message());
  Drive drive = Drive::create(p.out, p.name.empty() ? p.out.filename().string() : p.name, r.fps);
  nlohmann::json info{{"source_video", fs::absolute(p.video).string()}};

  if (p.extract) {
    r.frames = extractFrames(cap, p.out, p.jpegQuality, countProp > 0 ? static_cast<std::size_t>(countProp) : 0, control);
    if (r.frames == 0) throw InputError(p.video.string(), "frame 0", "the video holds no decodable frame");
    drive.setFramesPattern(FrameWriter::framesPattern());
    r.storage = "images";
  } else {
    cap.release();
    const std::string name = "video" + p.video.extension().string();
    placeVideo(p.video, p.out / name, p.symlink);
    drive.setVideo(name);
    // The same frame count the drive's reader will see.
    r.frames = drive.openFrames()->frameCount();
    r.storage = "video";
    control.report(1, 1);
  }

  if (!p.imu.empty()) {
    AccelStream accel;
    accel.setExtraColumns({"time_ms"});
    const auto& values = r.log.axis[static_cast<std::size_t>(r.lateral.axis)];
    const int last = static_cast<int>(r.frames) - 1;
    for (std::size_t i = 0; i < r.log.size(); ++i) {
      const double videoMs = r.log.timeS[i] * 1000.0 + p.offsetMs;
      // The frame shown when the sample was taken; the tiny epsilon keeps a
      // sample exactly on a frame's start (in decimal) on that frame.
      const double f = std::floor(videoMs * r.fps / 1000.0 + 1e-9);
      if (f < 0) {
        ++r.samplesBeforeVideo;
        continue;
      }
      if (f > last) {
        ++r.samplesAfterVideo;
        continue;
      }
      accel.append({static_cast<int>(f), r.lateral.sign * values[i], {std::round(videoMs * 1000.0) / 1000.0}});
    }
    if (p.onePerFrame) {
      const PerFrameAccel pf = accel.perFrame(0, last);
      AccelStream one;
      for (int k = 0; k <= last; ++k)
        if (!std::isnan(pf.lateral[static_cast<std::size_t>(k)])) one.append({k, pf.lateral[static_cast<std::size_t>(k)], {}});
      accel = std::move(one);
    }
    r.samplesWritten = accel.samples().size();
    accel.write(drive.accelPath());
    info["imu"] = fs::absolute(p.imu).string();
  }
  // drive.json last: until it exists the folder is not a drive.
  info["result"] = r.toJson();
  if (!p.imu.empty()) info["offset_ms"] = p.offsetMs;
  drive.extra()["import"] = info;
  drive.save();
  return r;
}

}  // namespace digihead
