#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>
#include <memory>
#include <stdexcept>
#include <stop_token>

#include <nlohmann/json.hpp>

#include "accel/accel_drive_methods.h"
#include "command_progress.h"
#include "commands.h"
#include "output_checks.h"
#include "drive/drive.h"
#include "drive/unreadable_frames.h"
#include "drive/number_format.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/detection_file.h"
#include "movement/drive_movement_detection.h"
#include "movement/movement_classifier.h"
#include "movement/movement_detector.h"

namespace digihead::cli {

namespace {

// Same frames, same workers, same decoding: first decode only, then detect.
void runBenchmark(const Drive& drive, const std::string& method, const DriveDetectionOptions& o, const FrameRange& range,
                  bool json) {
  using Clock = std::chrono::steady_clock;
  const auto source = drive.openFrames();
  const std::string detector = detectorOfVisualMethod(method);
  const FrameMode mode = createMovementDetector(detector, defaultMovementDetectorOptions(detector))->preferredFrameMode();
  std::vector<int> frames = source->presentFrames(range);
  const int workers = o.workers > 0 ? o.workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto t0 = Clock::now();
  {
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
      pool.emplace_back([&] {
        const auto reader = source->clone();
        for (std::size_t i = next++; i < frames.size(); i = next++)
          o.unreadable ? o.unreadable->read(*reader, frames[i], mode) : reader->read(frames[i], mode);
      });
    for (auto& t : pool) t.join();
  }
  const double decodeSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  t0 = Clock::now();
  // A calibrated method calibrates itself on the drive's hand dots (among these frames when the range is whole).
  CalibratedMethodOptions calibrated;
  calibrated.detection = o;
  const auto estimates = visualMethodEstimates(drive, method, frames, calibrated, JobControl{});
  const double detectSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const int lag = o.lag > 0 ? o.lag : drive.movementLag();
  std::size_t pairs = 0;  // frames that had a partner t−lag, i.e. were detected
  for (const auto& e : estimates) pairs += source->has(e.frame - lag);
  const double decodeRate = static_cast<double>(estimates.size()) / decodeSeconds;
  const double pairRate = static_cast<double>(pairs) / detectSeconds;
  const cv::Size size = source->frameSize();
  if (json) {
    std::cout << nlohmann::json{{"drive", drive.name()}, {"method", method}, {"width", size.width},
                                {"height", size.height}, {"workers", workers}, {"frames", estimates.size()},
                                {"pairs", pairs}, {"decode_frames_per_s", decodeRate}, {"pairs_per_s", pairRate}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("%s %dx%d, %s, %d workers: decode only %.1f frames/s; detection %.1f frame pairs/s (%zu pairs, decoding included)\n",
                drive.name().c_str(), size.width, size.height, method.c_str(), workers, decodeRate, pairRate, pairs);
  }
}

}  // namespace

void addDetectCommand(CLI::App& app) {
  struct Options {
    std::string drive, method = "klt", out, range, model, calibration;
    int lag = 0, workers = 0;
    bool json = false, bench = false, strict = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("detect", "Detect the movement of every frame visually (thesis 4.6)");
  cmd->add_option("DRIVE", opt->drive, "Drive folder")->required();
  cmd->add_option("--method", opt->method, "Movement method")->check(CLI::IsMember(detectionMethodNames()))->capture_default_str();
  cmd->add_option("--model", opt->model, "Accelerometer model (train-accel) for accel-lsq, accel-tree and fused");
  cmd->add_option("--calibration", opt->calibration,
                  "Movement calibration (calibrate-movement) for klt-cal/thesis-cal; without it they are calibrated "
                  "on the drive's own hand movement dots (docs/movement.md)");
  cmd->add_option("--out", opt->out, "Write the detection CSV here (docs/formats.md) instead of to stdout");
  cmd->add_option("--range", opt->range, "Frames A to B-1 (half-open A:B, as annotate's; A: or :B leave an end open)");
  cmd->add_option("--lag", opt->lag, "Frames between the pair (default: the drive's movement_lag)");
  cmd->add_option("--workers", opt->workers, "Threads (default: all cores)");
  cmd->add_flag("--json", opt->json, "Machine-readable output on stdout");
  cmd->add_flag("--strict", opt->strict,
                "A frame that cannot be decoded is fatal (default: it is reported on stderr and skipped)");
  cmd->add_flag("--bench", opt->bench,
                "Print the speed (frame pairs/s, decoding included) beside the decode-only rate of the same frames");
  cmd->callback([opt] {
    // Ctrl-C stops the job between frames; nothing is written then (the output
    // file is written once, atomically, at the end).
    const CommandProgress progress(CommandProgress::Style::Bar);
    if (opt->lag < 0) throw std::invalid_argument("--lag must be at least 1 (0 = the drive's movement_lag)");
    if (opt->workers < 0) throw std::invalid_argument("--workers must be at least 1 (0 = all cores)");
    refuseOutputsInDrives({opt->out}, {opt->drive});
    const Drive drive = Drive::open(opt->drive);
    {
      const auto source = drive.openFrames();
      const int lag = opt->lag > 0 ? opt->lag : drive.movementLag();
      const long long span = static_cast<long long>(source->lastFrame()) - source->firstFrame();
      if (lag > span)
        throw std::invalid_argument("--lag " + std::to_string(lag) + " is longer than the drive (frames " +
                                    std::to_string(source->firstFrame()) + " to " + std::to_string(source->lastFrame()) +
                                    "): no frame would have a partner");
    }
    UnreadableFrames unreadable(opt->strict ? UnreadableFramePolicy::Fail : UnreadableFramePolicy::Skip);
    DriveDetectionOptions o;
    o.lag = opt->lag;
    o.workers = opt->workers;
    o.unreadable = &unreadable;
    if (opt->bench) {
      if (isAccelMethod(opt->method))
        throw std::invalid_argument("--bench measures the visual methods (thesis, klt, thesis-cal, klt-cal), not " + opt->method);
      runBenchmark(drive, opt->method, o, parseFrameRange(opt->range), opt->json);
      return;
    }
    const JobControl job = progress.stage("detect");
    AccelMethodOptions accel = accelMethodOptions(opt->model);
    accel.visual = o;
    CalibratedMethodOptions calibrated;
    if (!opt->calibration.empty()) calibrated.calibration = MovementCalibration::load(opt->calibration);
    calibrated.detection = o;
    accel.visualCalibration = calibrated.calibration;
    const FrameRange range = parseFrameRange(opt->range);
    const auto estimates = isAccelMethod(opt->method) ? accelMethodEstimates(drive, opt->method, range, accel, job)
                                                      : visualMethodEstimates(drive, opt->method, range, calibrated, job);
    if (unreadable.count() > 0) std::cerr << "warning: " << unreadable.summary() << "\n";
    const int width = drive.frameSize().width;
    const MovementClassifier classifier;
    if (!opt->out.empty()) writeDetections(opt->out, estimates, width, classifier);
    if (opt->json) {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& e : estimates) {
        nlohmann::json r = {{"frame", e.frame}, {"points", e.points}, {"inliers", e.inliers},
                            {"confidence", e.confidence}, {"flags", e.flags}};
        if (e.valid()) {
          const MovementClass c = classifier.classify(e.shiftX, width);
          r["shift_x"] = e.shiftX;
          r["shift_y"] = e.shiftY;
          r["class"] = c;
          r["class_name"] = classifier.name(c);
        } else {
          r["shift_x"] = r["shift_y"] = r["class"] = r["class_name"] = nullptr;
        }
        if (e.valid() && std::isfinite(e.rotationShiftX)) r["rotation_shift_x"] = e.rotationShiftX;
        else r["rotation_shift_x"] = nullptr;
        rows.push_back(r);
      }
      nlohmann::json skipped = nlohmann::json::array();
      for (const auto& f : unreadable.skipped())
        skipped.push_back({{"frame", f.frame}, {"file", f.file}, {"reason", f.reason}});
      const nlohmann::json j = {{"drive", drive.name()},
                                {"method", opt->method},
                                {"lag", opt->lag > 0 ? opt->lag : drive.movementLag()},
                                {"width", width},
                                {"frames", rows},
                                {"skipped_frames", skipped}};
      std::cout << j.dump(2) << "\n";
    } else if (opt->out.empty()) {
      std::cout << formatDetections(estimates, width, classifier);
    } else {
      std::size_t valid = 0;
      for (const auto& e : estimates) valid += e.valid();
      std::cout << "wrote " << opt->out << ": " << estimates.size() << " frames, " << valid << " with an estimate\n";
    }
  });
}

}  // namespace digihead::cli
