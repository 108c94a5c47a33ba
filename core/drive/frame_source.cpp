#include "drive/frame_source.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {
// VideoSource::m_next when the capture's position is unknown (after a failure).
constexpr int kUnknownPosition = std::numeric_limits<int>::min();
}  // namespace

UnreadableFrameError::UnreadableFrameError(std::string file, int frame, const std::string& what)
    : InputError(std::move(file), "frame " + std::to_string(frame), what), m_frame(frame) {}

bool FrameSource::has(int frame) const {
  if (frame < m_first || frame > m_last) return false;
  return m_present[static_cast<std::size_t>(frame - m_first)];
}

std::vector<int> FrameSource::missingFrames() const {
  std::vector<int> out;
  for (int f = m_first; f <= m_last; ++f)
    if (!m_present[static_cast<std::size_t>(f - m_first)]) out.push_back(f);
  return out;
}

std::vector<int> FrameSource::presentFrames() const {
  std::vector<int> out;
  out.reserve(m_count);
  for (int f = m_first; f <= m_last; ++f)
    if (m_present[static_cast<std::size_t>(f - m_first)]) out.push_back(f);
  return out;
}

std::vector<int> FrameSource::presentFrames(const FrameRange& range) const {
  std::vector<int> out;
  for (int f : presentFrames())
    if (range.contains(f)) out.push_back(f);
  return out;
}

void FrameSource::checkSize(const cv::Mat& m, int frame, FrameMode mode) const {
  const cv::Size expect = mode == FrameMode::GrayHalf ? cv::Size((m_size.width + 1) / 2, (m_size.height + 1) / 2) : m_size;
  if (m.size() != expect)
    throw UnreadableFrameError(describe(frame), frame,
                     "size " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + " differs from the drive's " +
                         std::to_string(expect.width) + "x" + std::to_string(expect.height));
}

cv::Mat convertFrame(const cv::Mat& decoded, FrameMode mode) {
  cv::Mat out;
  switch (mode) {
    case FrameMode::Color:
      if (decoded.channels() == 3) return decoded;
      if (decoded.channels() == 1) cv::cvtColor(decoded, out, cv::COLOR_GRAY2BGR);
      else cv::cvtColor(decoded, out, cv::COLOR_BGRA2BGR);
      return out;
    case FrameMode::Gray:
    case FrameMode::GrayHalf: {
      cv::Mat grey;
      if (decoded.channels() == 1) grey = decoded;
      else if (decoded.channels() == 3) cv::cvtColor(decoded, grey, cv::COLOR_BGR2GRAY);
      else cv::cvtColor(decoded, grey, cv::COLOR_BGRA2GRAY);
      if (mode == FrameMode::Gray) return grey;
      // Round odd sizes up, as libjpeg's scaled decode does.
      cv::resize(grey, out, cv::Size((grey.cols + 1) / 2, (grey.rows + 1) / 2), 0, 0, cv::INTER_AREA);
      return out;
    }
  }
  return decoded;
}

// ---------------------------------------------------------------- images

ImageSequenceSource::ImageSequenceSource(fs::path driveDir, std::string pattern)
    : m_dir(std::move(driveDir)), m_pattern(std::move(pattern)) {
  const fs::path rel(m_pattern);
  const std::string file = rel.filename().string();
  m_framesDir = m_dir / rel.parent_path();
  const std::size_t pct = file.find('%');
  if (pct == std::string::npos || file.find('%', pct + 1) != std::string::npos)
    throw InputError((m_dir / "drive.json").string(), "key 'frames'",
                     "pattern '" + m_pattern + "' must contain exactly one %d or %0Nd in the file name");
  std::size_t i = pct + 1;
  std::string widthText;
  while (i < file.size() && std::isdigit(static_cast<unsigned char>(file[i]))) widthText += file[i++];
  if (i >= file.size() || file[i] != 'd')
    throw InputError((m_dir / "drive.json").string(), "key 'frames'", "pattern '" + m_pattern + "' must use %d or %0Nd");
  if (widthText.size() > 2)
    throw InputError((m_dir / "drive.json").string(), "key 'frames'", "pattern '" + m_pattern + "': padding width is too large");
  m_width = widthText.empty() ? 0 : std::stoi(widthText);
  m_prefix = file.substr(0, pct);
  m_suffix = file.substr(i + 1);

  std::error_code ec;
  if (!fs::is_directory(m_framesDir, ec))
    throw InputError(m_framesDir.string(), "", "frames folder does not exist");

  std::vector<int> numbers;
  for (const auto& entry : fs::directory_iterator(m_framesDir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= m_prefix.size() + m_suffix.size()) continue;
    if (name.compare(0, m_prefix.size(), m_prefix) != 0) continue;
    if (name.compare(name.size() - m_suffix.size(), m_suffix.size(), m_suffix) != 0) continue;
    const std::string digits = name.substr(m_prefix.size(), name.size() - m_prefix.size() - m_suffix.size());
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      continue;
    // Only names the pattern would produce (so 12.jpg and 000012.jpg are not both frame 12).
    if (m_width > 0 && digits.size() < static_cast<std::size_t>(m_width)) continue;
    if (digits.size() > 1 && digits[0] == '0' && digits.size() != static_cast<std::size_t>(m_width)) continue;
    int n = 0;
    auto [p, err] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (err != std::errc()) continue;
    numbers.push_back(n);
  }
  if (numbers.empty())
    throw InputError(m_framesDir.string(), "", "no frame matches the pattern '" + m_pattern + "'");
  std::sort(numbers.begin(), numbers.end());
  numbers.erase(std::unique(numbers.begin(), numbers.end()), numbers.end());
  m_first = numbers.front();
  m_last = numbers.back();
  m_count = numbers.size();
  m_present.assign(static_cast<std::size_t>(m_last - m_first + 1), false);
  for (int n : numbers) m_present[static_cast<std::size_t>(n - m_first)] = true;

  // The size comes from the first frame that decodes, so a corrupt first frame
  // is skipped like any other instead of making the whole drive unreadable.
  cv::Mat first;
  for (int f = m_first; f <= m_last && first.empty(); ++f)
    if (has(f)) first = cv::imread(pathOf(f).string(), cv::IMREAD_UNCHANGED);
  if (first.empty())
    throw InputError(m_framesDir.string(), "", "none of the " + std::to_string(m_count) + " frames can be decoded");
  m_size = first.size();
  m_color = first.channels() >= 3;
}

fs::path ImageSequenceSource::pathOf(int frame) const {
  std::string digits = std::to_string(frame);
  if (static_cast<int>(digits.size()) < m_width) digits.insert(0, static_cast<std::size_t>(m_width) - digits.size(), '0');
  return m_framesDir / (m_prefix + digits + m_suffix);
}

std::string ImageSequenceSource::describe(int frame) const { return pathOf(frame).string(); }

namespace {

bool isJpegName(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".jpg" || ext == ".jpeg" || ext == ".JPG" || ext == ".JPEG";
}

// libjpeg decodes a truncated file without error (the missing rows come out
// grey, with only a warning on stderr), so truncation is checked here: the
// end-of-image marker FF D9 must follow the last start-of-scan marker FF DA.
// Neither pair can occur inside entropy-coded data (FF is stuffed as FF 00),
// so this holds for every whole JPEG, trailing bytes after the image allowed.
bool jpegIsWhole(const std::vector<unsigned char>& b) {
  std::size_t lastSos = std::string::npos, lastEoi = std::string::npos;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    if (b[i] != 0xFF) continue;
    if (b[i + 1] == 0xDA) lastSos = i;
    else if (b[i + 1] == 0xD9) lastEoi = i;
  }
  return lastSos != std::string::npos && lastEoi != std::string::npos && lastEoi > lastSos;
}

std::vector<unsigned char> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff size = in.tellg();
  if (size <= 0) return {};
  std::vector<unsigned char> b(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(b.data()), size)) return {};
  return b;
}

}  // namespace

cv::Mat ImageSequenceSource::read(int frame, FrameMode mode) {
  if (!has(frame)) throw InputError(describe(frame), "frame " + std::to_string(frame), "frame is missing from the drive");
  const fs::path path = pathOf(frame);
  const std::string p = path.string();
  const std::vector<unsigned char> bytes = readBytes(path);
  if (bytes.empty()) throw UnreadableFrameError(p, frame, "cannot read the image file (empty or unreadable)");
  const bool jpeg = isJpegName(path);
  if (jpeg && !jpegIsWhole(bytes)) throw UnreadableFrameError(p, frame, "truncated JPEG (no end-of-image marker after the image data)");
  cv::Mat m;
  switch (mode) {
    case FrameMode::Color: m = cv::imdecode(bytes, cv::IMREAD_COLOR); break;
    case FrameMode::Gray: m = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE); break;
    case FrameMode::GrayHalf: {
      // libjpeg scales during decoding (rounding odd sizes up); other formats
      // are reduced after decoding the same way, so sizes agree across formats.
      if (jpeg) m = cv::imdecode(bytes, cv::IMREAD_REDUCED_GRAYSCALE_2);
      else if (cv::Mat grey = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE); !grey.empty()) m = convertFrame(grey, FrameMode::GrayHalf);
      break;
    }
  }
  if (m.empty()) throw UnreadableFrameError(p, frame, "cannot decode image (corrupt or truncated)");
  checkSize(m, frame, mode);
  return m;
}

std::unique_ptr<FrameSource> ImageSequenceSource::clone() const {
  return std::unique_ptr<FrameSource>(new ImageSequenceSource(*this));
}

// ---------------------------------------------------------------- video

VideoSource::VideoSource(fs::path videoPath, int firstFrame) : m_path(std::move(videoPath)) {
  openCapture();
  const double count = m_cap->get(cv::CAP_PROP_FRAME_COUNT);
  cv::Mat frame;
  if (!m_cap->read(frame) || frame.empty()) throw InputError(m_path.string(), "frame 0", "video holds no decodable frame");
  m_size = frame.size();
  m_color = frame.channels() >= 3;
  m_first = firstFrame;
  m_count = count >= 1 ? static_cast<std::size_t>(count) : 1;
  m_last = m_first + static_cast<int>(m_count) - 1;
  m_present.assign(m_count, true);
  m_next = m_first + 1;
}

VideoSource::~VideoSource() = default;

void VideoSource::openCapture() {
  std::error_code ec;
  if (!fs::exists(m_path, ec)) throw InputError(m_path.string(), "", "video file does not exist");
  m_cap = std::make_unique<cv::VideoCapture>(m_path.string(), cv::CAP_FFMPEG);
  if (!m_cap->isOpened()) m_cap = std::make_unique<cv::VideoCapture>(m_path.string(), cv::CAP_ANY);
  if (!m_cap->isOpened()) throw InputError(m_path.string(), "", "cannot open video");
  m_next = m_first;
}

std::string VideoSource::describe(int frame) const {
  return m_path.string() + " (frame " + std::to_string(frame) + ")";
}

cv::Mat VideoSource::read(int frame, FrameMode mode) {
  if (!has(frame)) throw InputError(m_path.string(), "frame " + std::to_string(frame), "frame is outside the video");
  if (frame != m_next) {
    // Seeking backwards or far ahead: let the backend seek; a short skip forward is cheaper by grabbing.
    // After a failed read the position is unknown, so seek.
    if (m_next != kUnknownPosition && frame > m_next && frame - m_next <= 30) {
      while (m_next < frame) {
        if (!m_cap->grab()) {
          const int at = m_next;
          m_next = kUnknownPosition;
          throw UnreadableFrameError(m_path.string(), frame, "video ended early (at frame " + std::to_string(at) + ")");
        }
        ++m_next;
      }
    } else {
      m_cap->set(cv::CAP_PROP_POS_FRAMES, frame - m_first);
      m_next = frame;
    }
  }
  cv::Mat decoded;
  if (!m_cap->read(decoded) || decoded.empty()) {
    m_next = kUnknownPosition;
    throw UnreadableFrameError(m_path.string(), frame, "video ended early or the frame cannot be decoded");
  }
  ++m_next;
  cv::Mat out = convertFrame(decoded, mode);
  checkSize(out, frame, mode);
  return out;
}

std::unique_ptr<FrameSource> VideoSource::clone() const {
  return std::make_unique<VideoSource>(m_path, m_first);
}

}  // namespace digihead
