#include "record/frame_writer.h"

#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/frame_file_name.h"

namespace digihead {

std::string FrameWriter::jpegName(int frame) { return frameFileName(frame, "jpg"); }

FrameWriter::FrameWriter(FrameWriterParams p) : m_p(std::move(p)) {
  std::error_code ec;
  std::filesystem::create_directories(m_p.video ? m_p.driveDir : m_p.driveDir / "frames", ec);
  if (ec) throw OutputError((m_p.driveDir / "frames").string(), "cannot create the folder: " + ec.message());
  const int n = m_p.video ? 1 : std::max(1, m_p.threads);
  for (int i = 0; i < n; ++i) m_threads.emplace_back([this] { run(); });
}

FrameWriter::~FrameWriter() { close(); }

bool FrameWriter::push(int frame, cv::Mat image) {
  {
    std::lock_guard lock(m_mutex);
    if (m_closing) return false;
    const bool full = m_images >= m_p.queueCapacity || !m_error.empty();
    if (!full) {
      m_queue.push_back({frame, std::move(image)});
      ++m_images;
    } else if (m_p.video && m_error.empty()) {
      m_queue.push_back({frame, cv::Mat()});  // a placeholder costs no memory
    }
    m_ready.notify_one();
    if (!full) return true;
  }
  return false;
}

void FrameWriter::run() {
  for (;;) {
    Item item;
    {
      std::unique_lock lock(m_mutex);
      m_ready.wait(lock, [&] { return m_closing || !m_queue.empty(); });
      if (m_queue.empty()) return;
      item = std::move(m_queue.front());
      m_queue.pop_front();
      if (!item.image.empty()) --m_images;
      if (!m_error.empty()) continue;
    }
    try {
      writeOne(item);
    } catch (const std::exception& e) {
      std::lock_guard lock(m_mutex);
      if (m_error.empty()) m_error = e.what();
    }
  }
}

void FrameWriter::writeOne(Item& item) {
  if (!m_p.video) {
    if (item.image.empty()) return;
    std::vector<unsigned char> bytes;
    if (!cv::imencode(".jpg", item.image, bytes, {cv::IMWRITE_JPEG_QUALITY, m_p.jpegQuality}))
      throw OutputError((m_p.driveDir / "frames" / jpegName(item.frame)).string(), "JPEG encoding failed");
    writeFileAtomically(m_p.driveDir / "frames" / jpegName(item.frame), bytes);
    ++m_written;
    return;
  }
  // Video: one thread, items in frame order.
  if (item.image.empty()) {
    if (m_lastVideoFrame.empty()) return;  // nothing to repeat yet: cannot happen after the first frame
    item.image = m_lastVideoFrame;
  }
  const std::filesystem::path file = m_p.driveDir / m_p.videoFile;
  if (!m_video) {
    m_video = std::make_unique<cv::VideoWriter>();
    // OpenCV's FFmpeg writer takes no quality parameter; Motion-JPEG at its default quality.
    const bool ok = m_video->open(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), m_p.fps,
                                  item.image.size());
    if (!ok) throw OutputError(file.string(), "cannot open a Motion-JPEG video writer");
  }
  m_video->write(item.image);
  m_lastVideoFrame = item.image;
  ++m_written;
}

std::size_t FrameWriter::waiting() const {
  std::lock_guard lock(m_mutex);
  return m_queue.size();
}

std::string FrameWriter::error() const {
  std::lock_guard lock(m_mutex);
  return m_error;
}

void FrameWriter::close() {
  {
    std::lock_guard lock(m_mutex);
    m_closing = true;
  }
  m_ready.notify_all();
  for (auto& t : m_threads)
    if (t.joinable()) t.join();
  m_threads.clear();
  if (m_video) {
    m_video->release();
    m_video.reset();
  }
}

}  // namespace digihead
