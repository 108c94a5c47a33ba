#include "record/drive_recorder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"
#include "drive/drive.h"
#include "drive/number_format.h"
#include "record/accel_line.h"
#include "record/accel_port.h"
#include "record/csv_appender.h"
#include "record/frame_writer.h"
#include "record/sample_frame_assigner.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {

bool isDeviceIndex(const std::string& s) {
  return !s.empty() && s.size() < 4 && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

bool isPipeline(const std::string& s) { return s.find('!') != std::string::npos; }

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

nlohmann::json RecordStats::toJson() const {
  return {{"frames_captured", framesCaptured},
          {"frames_written", framesWritten},
          {"frames_dropped", framesDropped},
          {"frames_late", framesLate},
          {"accel_samples", accelSamples},
          {"accel_before_first_frame", accelBeforeFirstFrame},
          {"accel_malformed_lines", accelMalformedLines},
          {"first_malformed_line", firstMalformedLine},
          {"elapsed_s", elapsedS},
          {"measured_fps", measuredFps},
          {"running", running},
          {"end_reason", endReason}};
}

DriveRecorder::DriveRecorder(RecordParams p) : m_p(std::move(p)) {}

DriveRecorder::~DriveRecorder() {
  try {
    stop();
  } catch (...) {
    // A destructor must not throw; stop() already recorded what it could.
  }
}

double DriveRecorder::nowMs() const {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - m_t0).count();
}

void DriveRecorder::start() {
  if (m_started) throw std::logic_error("DriveRecorder::start called twice");
  if (!(m_p.fps > 0 && m_p.fps <= 1000)) throw InputError(m_p.camera, "", "fps must be in (0, 1000]");

  // The output folder must be new or empty: a recording never mixes with older files.
  std::error_code ec;
  if (fs::exists(m_p.out, ec) && !(fs::is_directory(m_p.out, ec) && fs::is_empty(m_p.out, ec)))
    throw OutputError(m_p.out.string(), "already exists and is not an empty folder");

  m_camera = std::make_unique<cv::VideoCapture>();
  const std::string& src = m_p.camera;
  if (isDeviceIndex(src)) {
    m_camera->open(std::stoi(src), cv::CAP_ANY);
  } else if (isPipeline(src)) {
    m_camera->open(src, cv::CAP_GSTREAMER);
  } else {
    m_camera->open(src, cv::CAP_ANY);
  }
  if (!m_camera->isOpened())
    throw InputError(src, "", isPipeline(src) ? "cannot open the GStreamer pipeline as a camera (does it end in appsink?)"
                                              : "cannot open the camera");
  const bool isFile = !isDeviceIndex(src) && !isPipeline(src) && fs::is_regular_file(src, ec);
  if (isDeviceIndex(src) || (!isPipeline(src) && !isFile)) {
    if (m_p.size.width > 0) {
      m_camera->set(cv::CAP_PROP_FRAME_WIDTH, m_p.size.width);
      m_camera->set(cv::CAP_PROP_FRAME_HEIGHT, m_p.size.height);
    }
    m_camera->set(cv::CAP_PROP_FPS, m_p.fps);
  }
  m_pace = m_p.pace == RecordParams::Pace::Always || (m_p.pace == RecordParams::Pace::Auto && isFile);

  if (!m_p.accel.empty()) m_port = std::make_unique<AccelPort>(m_p.accel, m_p.baud);

  fs::create_directories(m_p.out, ec);
  if (ec) throw OutputError(m_p.out.string(), "cannot create the folder: " + ec.message());
  m_startedUtc = utcNow();
  saveDriveJson(false);

  FrameWriterParams wp;
  wp.driveDir = m_p.out;
  wp.video = m_p.video;
  wp.fps = m_p.fps;
  wp.jpegQuality = m_p.jpegQuality;
  wp.queueCapacity = m_p.queueFrames;
  wp.threads = m_p.writerThreads;
  m_writer = std::make_unique<FrameWriter>(wp);
  m_frameTimes = std::make_unique<CsvAppender>(m_p.out / "frame_times.csv", "frame,time_ms,saved");
  m_assigner = std::make_unique<SampleFrameAssigner>([this](int frame, const TimedSample& s) { writeSample(frame, s); });

  m_started = true;
  m_t0 = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(m_mutex);
    m_stats.running = true;
  }
  m_captureThread = std::jthread([this](std::stop_token st) { captureLoop(st); });
  if (m_port) m_accelThread = std::jthread([this](std::stop_token st) { accelLoop(st); });
}

void DriveRecorder::captureLoop(std::stop_token stop) {
  std::string reason = "stopped";
  cv::Size size = m_p.size;
  const double periodMs = 1000.0 / m_p.fps;
  int frame = 0;
  double prevMs = -1;
  try {
    while (!stop.stop_requested()) {
      if (m_pace) {
        const auto due = m_t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double, std::milli>(frame * periodMs));
        std::this_thread::sleep_until(due);
      }
      cv::Mat image;  // a fresh buffer per frame: the writer and the preview keep theirs
      if (!m_camera->read(image) || image.empty()) {
        reason = "camera ended";
        break;
      }
      const double t = nowMs();
      if (m_p.durationS > 0 && t > m_p.durationS * 1000.0 && frame > 0) {
        reason = "duration reached";
        break;
      }
      if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
      else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
      if (size.width <= 0) size = image.size();
      if (image.size() != size) cv::resize(image, image, size, 0, 0, cv::INTER_AREA);

      m_assigner->onFrame(frame, t);
      const bool saved = m_writer->push(frame, image);
      m_frameTimes->appendRow(std::to_string(frame) + "," + formatNumber(std::round(t * 1000.0) / 1000.0) + "," +
                              (saved ? "1" : "0"));
      {
        std::lock_guard lock(m_mutex);
        ++m_stats.framesCaptured;
        if (!saved) ++m_stats.framesDropped;
        if (prevMs >= 0 && t - prevMs > 1.5 * periodMs) ++m_stats.framesLate;
        if (m_firstMs < 0) m_firstMs = t;
        m_lastMs = t;
        m_latest = image;
      }
      prevMs = t;
      ++frame;
    }
  } catch (const std::exception& e) {
    reason = std::string("error: ") + e.what();
  }
  std::lock_guard lock(m_mutex);
  m_stats.running = false;
  if (m_stats.endReason.empty()) m_stats.endReason = reason;
}

void DriveRecorder::accelLoop(std::stop_token stop) {
  // Offset from the device clock to ours: the smallest (arrival − device time)
  // seen, i.e. the least delayed line (serial transfer only ever adds delay).
  double offset = std::numeric_limits<double>::infinity();
  while (!stop.stop_requested()) {
    const auto line = m_port->readLine(std::chrono::milliseconds(50));
    if (!line) {
      if (m_port->ended()) break;
      continue;
    }
    const double arrival = nowMs();
    AccelLine a;
    const AccelLineKind kind = parseAccelLine(*line, a);
    if (kind == AccelLineKind::Ignored) continue;
    if (kind == AccelLineKind::Malformed) {
      std::lock_guard lock(m_mutex);
      if (m_stats.accelMalformedLines++ == 0) m_stats.firstMalformedLine = line->substr(0, 80);
      continue;
    }
    TimedSample s;
    s.timeMs = arrival;
    if (a.deviceMs) {
      offset = std::min(offset, arrival - *a.deviceMs);
      s.timeMs = *a.deviceMs + offset;
    }
    s.lateral = a.lateral;
    s.vertical = a.vertical;
    m_assigner->onSample(s);
  }
}

void DriveRecorder::writeSample(int frame, const TimedSample& s) {
  // Runs under the assigner's lock, so rows arrive one at a time and in order.
  try {
    if (!m_accelCsv) {
      m_accelHasVertical = s.vertical.has_value();
      std::string header = "frame,lateral";
      if (m_accelHasVertical) header += ",vertical";
      header += ",time_ms";
      m_accelCsv = std::make_unique<CsvAppender>(m_p.out / "accel.csv", header);
    }
    std::string row = std::to_string(frame) + "," + formatNumber(s.lateral);
    if (m_accelHasVertical) row += "," + formatNumber(s.vertical.value_or(0.0));
    row += "," + formatNumber(std::round(s.timeMs * 1000.0) / 1000.0);
    m_accelCsv->appendRow(row);
    std::lock_guard lock(m_mutex);
    ++m_stats.accelSamples;
  } catch (const std::exception& e) {
    std::lock_guard lock(m_mutex);
    if (m_stats.endReason.empty()) m_stats.endReason = std::string("error: ") + e.what();
  }
}

void DriveRecorder::saveDriveJson(bool complete) {
  Drive d = Drive::create(m_p.out, m_p.name.empty() ? m_p.out.filename().string() : m_p.name, m_p.fps);
  if (m_p.video) d.setVideo("video.avi");
  else d.setFramesPattern(FrameWriter::framesPattern());
  nlohmann::json rec{{"state", complete ? "complete" : "recording"},
                     {"camera", m_p.camera},
                     {"accelerometer", m_p.accel.string()},
                     {"started_utc", m_startedUtc},
                     {"clock", "steady (monotonic), ms since the recording started; see frame_times.csv"}};
  if (complete) rec["stats"] = stats().toJson();
  d.extra()["recording"] = rec;
  d.save();
}

RecordStats DriveRecorder::stats() const {
  // The assigner's lock is taken before ours in writeSample, so never inside ours.
  const std::size_t before = m_assigner ? m_assigner->beforeFirstFrame() : 0;
  std::lock_guard lock(m_mutex);
  RecordStats s = m_stats;
  if (m_writer) s.framesWritten = m_writer->written();
  s.accelBeforeFirstFrame = before;
  if (m_started) s.elapsedS = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_t0).count();
  if (m_stopped) s.elapsedS = m_stats.elapsedS;
  if (s.framesCaptured > 1 && m_lastMs > m_firstMs)
    s.measuredFps = static_cast<double>(s.framesCaptured - 1) / ((m_lastMs - m_firstMs) / 1000.0);
  return s;
}

cv::Mat DriveRecorder::latestFrame() const {
  std::lock_guard lock(m_mutex);
  return m_latest;
}

void DriveRecorder::stop() {
  if (!m_started || m_stopped) return;
  m_captureThread.request_stop();
  m_accelThread.request_stop();
  if (m_captureThread.joinable()) m_captureThread.join();
  if (m_accelThread.joinable()) m_accelThread.join();
  m_assigner->finish();
  m_writer->close();
  m_frameTimes.reset();
  m_accelCsv.reset();
  {
    std::lock_guard lock(m_mutex);
    m_stats.running = false;
    if (m_stats.endReason.empty()) m_stats.endReason = "stopped";
    if (const std::string e = m_writer->error(); !e.empty()) m_stats.endReason = "error: " + e;
    m_stats.elapsedS = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_t0).count();
    m_stopped = true;
  }
  m_camera->release();
  saveDriveJson(true);
}

}  // namespace digihead
