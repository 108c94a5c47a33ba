#include "movement/drive_movement_detection.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <thread>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "common/error.h"

namespace digihead {

MovementDetectorOptions driveDetectorOptions(const Drive& drive, const FrameSource& frames, FrameMode mode,
                                             MovementDetectorOptions base) {
  base.inputScale = mode == FrameMode::GrayHalf ? 2.0 : 1.0;
  base.fullWidth = frames.frameSize().width;
  if (base.focalPx <= 0) {
    const auto& x = drive.extra();
    if (x.contains("intrinsics") && x["intrinsics"].is_object() && x["intrinsics"].contains("fx") &&
        x["intrinsics"]["fx"].is_number())
      base.focalPx = x["intrinsics"]["fx"].get<double>();
  }
  return base;
}

std::vector<MovementEstimate> detectDriveMovement(const Drive& drive, const std::string& method,
                                                  const DriveDetectionOptions& options, std::vector<int> frames,
                                                  const JobControl& job) {
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  const std::unique_ptr<FrameSource> source = drive.openFrames();
  // Created first so an unknown name fails before any work.
  const FrameMode mode =
      options.frameMode ? *options.frameMode
                        : createMovementDetector(method, defaultMovementDetectorOptions(method))->preferredFrameMode();
  const auto detector = createMovementDetector(method, driveDetectorOptions(drive, *source, mode, options.detector));
  const int lag = options.lag > 0 ? options.lag : drive.movementLag();
  // A detector that tracks through the frames between t−lag and t gets them all.
  const bool chained = detector->tracksThroughFrames();

  std::vector<MovementEstimate> out(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    out[i].frame = frames[i];
    out[i].flags = kNoEstimate;
  }
  // Frames that can be estimated: present, with a present partner.
  std::vector<std::size_t> work;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (source->has(frames[i]) && source->has(frames[i] - lag)) work.push_back(i);
  if (work.empty()) return out;

  const int workers = options.workers > 0 ? options.workers
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::size_t chunks = std::min<std::size_t>(
      work.size(), options.chunks > 0 ? static_cast<std::size_t>(options.chunks) : static_cast<std::size_t>(workers) * 2);
  std::atomic<std::size_t> done{0};
  const std::size_t total = work.size();

  auto runChunk = [&](std::size_t c) {
    const std::size_t begin = work.size() * c / chunks, end = work.size() * (c + 1) / chunks;
    // The chunk's frames t, ascending: frame f is a t (kAsLater) and/or the
    // partner of t = f + lag (kAsEarlier).
    std::vector<int> chunkFrames;
    chunkFrames.reserve(end - begin);
    for (std::size_t k = begin; k < end; ++k) chunkFrames.push_back(frames[work[k]]);
    auto isT = [&](int f) { return std::binary_search(chunkFrames.begin(), chunkFrames.end(), f); };
    const std::unique_ptr<FrameSource> reader = source->clone();
    // Frames still needed (t−lag … t), decoded and prepared once each: every
    // frame serves as t and as t−lag, so its per-frame work is shared.
    std::map<int, std::unique_ptr<const PreparedFrame>> window;
    auto get = [&](int f) -> const PreparedFrame* {
      auto it = window.find(f);
      if (it == window.end()) {
        std::unique_ptr<const PreparedFrame> prepared;
        if (source->has(f)) {
          const cv::Mat m = options.unreadable ? options.unreadable->read(*reader, f, mode) : reader->read(f, mode);
          if (!m.empty() && chained) {
            const auto before = window.find(f - 1);
            prepared = detector->prepareAfter(m, before == window.end() ? nullptr : before->second.get());
          } else if (!m.empty()) {
            prepared = detector->prepare(m, (isT(f) ? kAsLater : 0u) | (isT(f + lag) ? kAsEarlier : 0u));
          }
        }
        it = window.emplace(f, std::move(prepared)).first;
      }
      return it->second.get();  // null if the frame is missing, or unreadable and skipped
    };
    std::vector<const PreparedFrame*> chain;
    for (std::size_t k = begin; k < end; ++k) {
      if (job.stopRequested()) throw JobCancelled{};
      const std::size_t i = work[k];
      const int t = frames[i];
      // Decode in ascending order so a video reader never seeks backwards.
      chain.clear();
      for (int f = t - lag; f <= t; ++f)
        if (chained || f == t - lag || f == t) chain.push_back(get(f));
      if (chain.front() && chain.back()) {
        MovementEstimate e = detector->detectPreparedChain(chain).estimate;
        e.frame = t;
        out[i] = e;
      }
      const int keepFrom = (k + 1 < end ? frames[work[k + 1]] : t) - lag;
      window.erase(window.begin(), window.lower_bound(keepFrom));
      job.report(++done, total);
    }
  };
  tbb::task_arena arena(workers);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) { runChunk(c); }, tbb::simple_partitioner());
  });
  return out;
}

MovementDetection detectFrameMovement(const Drive& drive, FrameSource& frames, const std::string& method,
                                      const DriveDetectionOptions& options, int frame) {
  const FrameMode mode =
      options.frameMode ? *options.frameMode
                        : createMovementDetector(method, defaultMovementDetectorOptions(method))->preferredFrameMode();
  const auto detector = createMovementDetector(method, driveDetectorOptions(drive, frames, mode, options.detector));
  const int lag = options.lag > 0 ? options.lag : drive.movementLag();
  MovementDetection out;
  out.estimate.frame = frame;
  out.estimate.flags = kNoEstimate;
  if (!frames.has(frame) || !frames.has(frame - lag)) return out;
  if (!detector->tracksThroughFrames()) {
    out = detector->detect(frames.read(frame - lag, mode), frames.read(frame, mode));
  } else {
    // As a drive run prepares them: each frame after the one before it; a
    // missing or unreadable frame between the ends breaks the chain.
    std::vector<std::unique_ptr<const PreparedFrame>> prepared;
    for (int f = frame - lag; f <= frame; ++f) {
      cv::Mat m;
      if (f == frame - lag || f == frame) {
        m = frames.read(f, mode);
      } else if (frames.has(f)) {
        try {
          m = frames.read(f, mode);
        } catch (const InputError&) {
        }
      }
      const PreparedFrame* before = prepared.empty() ? nullptr : prepared.back().get();
      prepared.push_back(m.empty() ? nullptr : detector->prepareAfter(m, before));
    }
    std::vector<const PreparedFrame*> chain;
    for (const auto& p : prepared) chain.push_back(p.get());
    out = detector->detectPreparedChain(chain);
  }
  out.estimate.frame = frame;
  return out;
}


std::vector<MovementEstimate> detectDriveMovement(const Drive& drive, const std::string& method,
                                                  const DriveDetectionOptions& options, const FrameRange& range,
                                                  const JobControl& job) {
  return detectDriveMovement(drive, method, options, drive.openFrames()->presentFrames(range), job);
}

}  // namespace digihead
