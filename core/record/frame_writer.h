#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace cv {
class VideoWriter;
}

namespace digihead {

struct FrameWriterParams {
  std::filesystem::path driveDir;
  /// false: one JPEG per frame, `frames/%06d.jpg`; true: one video file.
  bool video = false;
  std::string videoFile = "video.avi";  ///< relative to driveDir (Motion-JPEG in AVI)
  double fps = 30;                      ///< written into the video's header
  int jpegQuality = 90;                 ///< 0 … 100, JPEG files (the video uses FFmpeg's default)
  std::size_t queueCapacity = 32;       ///< frames waiting to be encoded (≈ 0.9 MB each at 640×480)
  int threads = 1;                      ///< JPEG encoders (a video has one)
};

/// Writes captured frames without ever blocking the camera: frames wait in a
/// bounded queue for the encoder thread(s); when the queue is full the frame
/// is dropped and push() says so. A dropped frame keeps its number: in a JPEG
/// drive its file is simply missing (a gap `info` reports); in a video, where
/// every frame position must be filled, the previous frame is written again
/// so later frames keep their numbers.
class FrameWriter {
 public:
  explicit FrameWriter(FrameWriterParams p);
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Queues frame `frame` (numbers increase by one per call in video mode).
  /// @return false if the frame was dropped (queue full, or writing failed)
  bool push(int frame, cv::Mat image);
  /// Writes what is queued, stops the threads and closes the video.
  void close();

  std::size_t written() const { return m_written.load(); }
  std::size_t waiting() const;
  /// The first write failure (disk full, …), empty if none. After a failure
  /// every further frame is dropped.
  std::string error() const;

  static std::string framesPattern() { return "frames/%06d.jpg"; }
  static std::string jpegName(int frame);

 private:
  struct Item {
    int frame;
    cv::Mat image;  // empty = repeat the previous frame (video)
  };
  void run();
  void writeOne(Item& item);

  FrameWriterParams m_p;
  mutable std::mutex m_mutex;
  std::condition_variable m_ready;
  std::deque<Item> m_queue;
  std::size_t m_images = 0;  // queued items holding an image (the bounded part)
  bool m_closing = false;
  std::string m_error;
  std::atomic<std::size_t> m_written{0};
  std::unique_ptr<cv::VideoWriter> m_video;
  cv::Mat m_lastVideoFrame;
  std::vector<std::thread> m_threads;
};

}  // namespace digihead
