#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

namespace cv {
class VideoCapture;
}

namespace digihead {

class AccelPort;
class CsvAppender;
class FrameWriter;
class SampleFrameAssigner;
struct TimedSample;

/// What to record, and where (thesis section 3.1: the digital head's camera and
/// accelerometer, synchronised and saved for later analysis).
struct RecordParams {
  /// Anything cv::VideoCapture opens: a device index ("0"), a device or video
  /// file path, a URL, or a GStreamer pipeline (any text with a '!'; it must
  /// end in an appsink).
  std::string camera;
  /// The accelerometer's line stream (serial device, pty, FIFO, file, "-" =
  /// stdin); empty = record frames only.
  std::filesystem::path accel;
  int baud = 115200;                 ///< serial rate, for a terminal device
  std::filesystem::path out;         ///< the new drive folder (must not hold files yet)
  std::string name;                  ///< drive name; default = the folder's name
  double fps = 30;                   ///< asked of a device camera; written to drive.json
  cv::Size size;                     ///< asked of a device camera; 0×0 = its default. Frames of
                                     ///< another size are resized to it (or to the first frame's size)
  double durationS = 0;              ///< stop after this long; 0 = until stop() or the camera ends
  bool video = false;                ///< one Motion-JPEG video instead of JPEG files
  int jpegQuality = 90;
  std::size_t queueFrames = 32;      ///< frames the writer may hold before it drops
  int writerThreads = 1;             ///< JPEG encoders
  /// Sleep between reads to deliver `fps` in real time. Auto = only for a
  /// camera that is a plain file (a file decodes faster than real time;
  /// devices and live pipelines pace themselves).
  enum class Pace { Auto, Always, Never } pace = Pace::Auto;
};

/// Counters of a recording, safe to read while it runs.
struct RecordStats {
  std::size_t framesCaptured = 0;  ///< frames the camera delivered = frame numbers used (0 … n−1)
  std::size_t framesWritten = 0;   ///< saved (JPEG files, or video frames including repeats)
  std::size_t framesDropped = 0;   ///< captured but not saved (writer behind); their numbers stay
                                   ///< gaps (JPEG) or repeats of the previous frame (video)
  std::size_t framesLate = 0;      ///< frame intervals over 1.5 periods: the camera itself skipped
  std::size_t accelSamples = 0;    ///< rows written to accel.csv
  std::size_t accelBeforeFirstFrame = 0;  ///< samples older than frame 0 (no frame to take them)
  std::size_t accelMalformedLines = 0;    ///< lines that were not the line protocol
  std::string firstMalformedLine;
  double elapsedS = 0;       ///< since start()
  double measuredFps = 0;    ///< (frames − 1) / (t_last − t_first)
  bool running = false;
  std::string endReason;     ///< "stopped", "camera ended", "duration reached", or an error
  nlohmann::json toJson() const;
};

/// Records a drive live: a camera thread stamps and numbers every frame and
/// hands it to a FrameWriter (never blocking on the disk), an accelerometer
/// thread stamps every line on the same monotonic clock, and each sample goes
/// to the frame recorded at or before it (SampleFrameAssigner). The drive is
/// valid at every moment: drive.json is written first, accel.csv and
/// frame_times.csv grow a whole row at a time, frames are written atomically;
/// so Ctrl-C, a crash or SIGKILL leave a drive of everything saved so far.
///
/// Usage (CLI or the workbench's Record action):
///   DriveRecorder r(params); r.start();   // throws InputError / OutputError
///   while (r.stats().running) { show r.latestFrame(), r.stats() }
///   r.stop();                              // idempotent; finalises drive.json
class DriveRecorder {
 public:
  explicit DriveRecorder(RecordParams p);
  ~DriveRecorder();
  DriveRecorder(const DriveRecorder&) = delete;
  DriveRecorder& operator=(const DriveRecorder&) = delete;

  /// Opens the camera and the accelerometer, creates the drive and starts the
  /// threads. @throws InputError (a source cannot be opened), OutputError (the
  /// folder cannot be written, or already holds files)
  void start();
  /// Ends the recording, writes what is queued and completes drive.json with
  /// the statistics. Safe to call more than once and after the camera ended.
  void stop();
  /// running is false once the camera ended, the duration passed or stop() ran.
  RecordStats stats() const;
  /// The newest captured frame (BGR), for a live preview; empty before the first.
  cv::Mat latestFrame() const;
  const RecordParams& params() const { return m_p; }

 private:
  void captureLoop(std::stop_token stop);
  void accelLoop(std::stop_token stop);
  void writeSample(int frame, const TimedSample& s);
  void saveDriveJson(bool complete);
  double nowMs() const;

  RecordParams m_p;
  std::chrono::steady_clock::time_point m_t0;
  std::unique_ptr<cv::VideoCapture> m_camera;
  bool m_pace = false;
  std::unique_ptr<AccelPort> m_port;
  std::unique_ptr<FrameWriter> m_writer;
  std::unique_ptr<SampleFrameAssigner> m_assigner;
  std::unique_ptr<CsvAppender> m_frameTimes;
  std::unique_ptr<CsvAppender> m_accelCsv;  // created with the first sample (its fields fix the header)
  bool m_accelHasVertical = false, m_accelHasDevice = false;
  std::jthread m_captureThread, m_accelThread;
  mutable std::mutex m_mutex;  // guards m_stats, m_latest, m_firstMs/m_lastMs
  RecordStats m_stats;
  cv::Mat m_latest;
  double m_firstMs = -1, m_lastMs = -1;
  bool m_started = false, m_stopped = false;
  std::string m_startedUtc;
};

}  // namespace digihead
