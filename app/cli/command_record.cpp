#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include <opencv2/core/utils/logger.hpp>

#include "commands.h"
#include "output_checks.h"
#include "interrupt_guard.h"
#include "common/error.h"
#include "record/drive_recorder.h"

namespace digihead::cli {
namespace {

cv::Size parseSize(const std::string& s) {
  const auto x = s.find('x');
  try {
    if (x != std::string::npos) {
      const int w = std::stoi(s.substr(0, x)), h = std::stoi(s.substr(x + 1));
      if (w > 0 && h > 0) return {w, h};
    }
  } catch (const std::exception&) {
  }
  throw CLI::ValidationError("--size", "must be WIDTHxHEIGHT, e.g. 640x480, not '" + s + "'");
}

}  // namespace

void addRecordCommand(CLI::App& app) {
  struct Options {
    RecordParams p;
    std::string size, accel, pace = "auto";
    bool json = false, quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("record", "Record a drive live from a camera and an accelerometer (Ctrl-C stops)");
  cmd->add_option("--camera", opt->p.camera,
                  "Camera: device index (0), device or video file, URL, or a GStreamer pipeline ending in appsink")
      ->required();
  cmd->add_option("--accel", opt->accel, "Accelerometer line stream: serial device, pty, FIFO, file, or - for stdin");
  cmd->add_option("--baud", opt->p.baud, "Serial baud rate")->capture_default_str();
  cmd->add_option("--out", opt->p.out, "New drive folder (must not exist or be empty)")->required();
  cmd->add_option("--name", opt->p.name, "Drive name (default: the folder's name)");
  cmd->add_option("--fps", opt->p.fps, "Frame rate to ask of a device camera; recorded in drive.json")->capture_default_str();
  cmd->add_option("--size", opt->size, "Frame size WIDTHxHEIGHT (asked of a device; other frames are resized)");
  cmd->add_option("--duration", opt->p.durationS, "Stop after this many seconds (default: until Ctrl-C or the camera ends)");
  cmd->add_flag("--video", opt->p.video, "Write one Motion-JPEG video (video.avi) instead of JPEG frames");
  cmd->add_option("--quality", opt->p.jpegQuality, "JPEG quality 0..100")->capture_default_str()->check(CLI::Range(0, 100));
  cmd->add_option("--queue", opt->p.queueFrames, "Frames the writer may hold before dropping")->capture_default_str();
  cmd->add_option("--writers", opt->p.writerThreads, "JPEG encoder threads")->capture_default_str()->check(CLI::Range(1, 16));
  cmd->add_option("--pace", opt->pace, "Deliver a file camera at --fps: auto (files only), always, never")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "always", "never"}));
  cmd->add_flag("--json", opt->json, "Print the final statistics as JSON on stdout");
  cmd->add_flag("--quiet", opt->quiet, "No progress line on stderr");
  cmd->callback([opt] {
    refuseOutputsInDrives({opt->p.out.string()}, {});  // reads no drive: only a drive --out may lie in
    RecordParams p = opt->p;
    p.accel = opt->accel;
    if (!opt->size.empty()) p.size = parseSize(opt->size);
    p.pace = opt->pace == "always" ? RecordParams::Pace::Always
             : opt->pace == "never" ? RecordParams::Pace::Never
                                    : RecordParams::Pace::Auto;
    // GStreamer pipelines make OpenCV warn about positions a live source has not got.
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    DriveRecorder recorder(p);
    // Ctrl-C and SIGTERM end the recording cleanly; the drive stays valid either way.
    const InterruptGuard interrupt(/*alsoTerm=*/true);
    recorder.start();
    auto lastPrint = std::chrono::steady_clock::now();
    while (recorder.stats().running && !interrupt.interrupted()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!opt->quiet && std::chrono::steady_clock::now() - lastPrint > std::chrono::seconds(1)) {
        const RecordStats s = recorder.stats();
        std::cerr << "\rrecording " << static_cast<int>(s.elapsedS) << " s: " << s.framesCaptured << " frames ("
                  << s.framesDropped << " dropped), " << s.accelSamples << " samples" << std::flush;
        lastPrint = std::chrono::steady_clock::now();
      }
    }
    recorder.stop();
    const RecordStats s = recorder.stats();
    if (!opt->quiet) std::cerr << "\n";
    if (opt->json) {
      std::cout << s.toJson().dump(2) << "\n";
    } else {
      std::cout << "recorded     " << p.out.string() << " (" << s.endReason << ")\n"
                << "frames       " << s.framesCaptured << " captured, " << s.framesWritten << " written, " << s.framesDropped
                << " dropped, " << s.framesLate << " late; " << s.measuredFps << " fps measured\n"
                << "accelerometer " << s.accelSamples << " samples";
      if (s.accelBeforeFirstFrame) std::cout << ", " << s.accelBeforeFirstFrame << " before the first frame (not kept)";
      if (s.accelMalformedLines) std::cout << ", " << s.accelMalformedLines << " malformed lines (first: '" << s.firstMalformedLine << "')";
      std::cout << "\n";
    }
    if (s.endReason.rfind("error", 0) == 0) throw std::runtime_error(s.endReason.substr(7) + " (the drive holds what was saved before)");
  });
}

}  // namespace digihead::cli
