#include "drive/annotation_store.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/csv_table.h"
#include "drive/frame_file_name.h"
#include "drive/number_format.h"
#include "drive/png_header.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {

// A folder for output; failure is an OutputError naming it (not a bare filesystem_error).
void createFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string(), "cannot create the folder: " + ec.message());
}

}  // namespace

// ------------------------------------------------------------ movement dots

MovementDots MovementDots::read(const fs::path& path, std::optional<cv::Size> frameSize) {
  const CsvTable t = CsvTable::read(path);
  const int cf = t.requireColumn("frame"), cx = t.requireColumn("dot_x"), cy = t.requireColumn("dot_y");
  MovementDots m;
  std::vector<int> extraIdx;
  for (std::size_t c = 0; c < t.header().size(); ++c) {
    const int ci = static_cast<int>(c);
    if (ci == cf || ci == cx || ci == cy) continue;
    m.m_extraColumns.push_back(t.header()[c]);
    extraIdx.push_back(ci);
  }
  for (std::size_t r = 0; r < t.rowCount(); ++r) {
    MovementDot d;
    const long long f = t.integer(r, cf);
    if (f < 0 || f > 1'000'000'000) throw InputError(t.name(), "line " + std::to_string(t.lineOf(r)), "frame number out of range");
    d.frame = static_cast<int>(f);
    d.x = t.number(r, cx);
    d.y = t.number(r, cy);
    for (int c : extraIdx) d.extras.push_back(t.number(r, c));
    const std::string where = "line " + std::to_string(t.lineOf(r));
    // Half a pixel of slack: pixel centres are integers, so the frame spans [−0.5, W−0.5).
    if (frameSize && (d.x < -0.5 || d.y < -0.5 || d.x > frameSize->width - 0.5 || d.y > frameSize->height - 0.5))
      throw InputError(t.name(), where,
                       "dot (" + formatNumber(d.x) + ", " + formatNumber(d.y) + ") of frame " + std::to_string(d.frame) +
                           " lies outside the " + std::to_string(frameSize->width) + "x" + std::to_string(frameSize->height) +
                           " frame");
    if (m.m_dots.count(d.frame)) throw InputError(t.name(), where, "frame " + std::to_string(d.frame) + " has a second dot");
    m.m_dots.emplace(d.frame, std::move(d));
  }
  return m;
}

void MovementDots::write(const fs::path& path) const {
  std::string out = "frame,dot_x,dot_y";
  for (const auto& c : m_extraColumns) out += "," + c;
  out += '\n';
  for (const auto& [f, d] : m_dots) {
    out += std::to_string(f) + ',' + formatNumber(d.x) + ',' + formatNumber(d.y);
    for (double e : d.extras) out += ',' + formatNumber(e);
    out += '\n';
  }
  writeFileAtomically(path, out);
}

const MovementDot* MovementDots::find(int frame) const {
  auto it = m_dots.find(frame);
  return it == m_dots.end() ? nullptr : &it->second;
}

void MovementDots::set(MovementDot d) {
  if (!d.extras.empty() && d.extras.size() != m_extraColumns.size())
    throw std::invalid_argument("MovementDots::set: extras do not match columns");
  d.extras.resize(m_extraColumns.size(), 0.0);
  m_dots[d.frame] = std::move(d);
}

// ------------------------------------------------------------ region masks

void validateRegionMask(const cv::Mat& mask, const std::string& name) {
  if (mask.type() != CV_8UC1) throw std::invalid_argument(name + ": a region mask must be 8-bit single-channel");
  double mx = 0;
  cv::minMaxLoc(mask, nullptr, &mx);
  if (mx > 2) throw std::invalid_argument(name + ": a region mask may only hold 0, 1 and 2");
}

cv::Mat readRegionMask(const fs::path& path, cv::Size expected) {
  const std::string p = path.string();
  std::vector<unsigned char> bytes;
  {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : 0;
    if (size > 0) {
      bytes.resize(static_cast<std::size_t>(size));
      in.seekg(0);
      if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) bytes.clear();
    }
  }
  // Masks are PNG (docs/formats.md): anything else is refused before a decoder
  // sees it, and so is a header of the wrong size (it may claim gigapixels).
  const std::optional<cv::Size> header = pngImageSize(bytes);
  if (!header) throw InputError(p, "", "cannot decode region mask (missing, corrupt or truncated PNG)");
  if (expected.area() > 0 && *header != expected)
    throw InputError(p, "", "mask is " + std::to_string(header->width) + "x" + std::to_string(header->height) +
                                " but the frames are " + std::to_string(expected.width) + "x" + std::to_string(expected.height));
  cv::Mat m = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw InputError(p, "", "cannot decode region mask (missing, corrupt or truncated PNG)");
  if (m.depth() != CV_8U || m.channels() != 1)
    throw InputError(p, "", "a region mask must be 8-bit single-channel, found " + std::to_string(m.channels()) +
                                " channel(s) of " + std::to_string(m.elemSize1() * 8) + "-bit");
  if (expected.area() > 0 && m.size() != expected)
    throw InputError(p, "", "mask is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + " but the frames are " +
                                std::to_string(expected.width) + "x" + std::to_string(expected.height));
  for (int y = 0; y < m.rows; ++y) {
    const unsigned char* row = m.ptr<unsigned char>(y);
    for (int x = 0; x < m.cols; ++x)
      if (row[x] > 2)
        throw InputError(p, "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")",
                         "value " + std::to_string(row[x]) + " is not 0 (unannotated), 1 (safe) or 2 (unsafe)");
  }
  return m;
}

void writeRegionMask(const fs::path& path, const cv::Mat& mask, int pngCompression, WriteDurability durability) {
  validateRegionMask(mask, path.string());
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", mask, buf, {cv::IMWRITE_PNG_COMPRESSION, pngCompression}))
    throw OutputError(path.string(), "PNG encoding failed");
  writeFileAtomically(path, buf, durability);
}

// ------------------------------------------------------------ store

fs::path AnnotationStore::maskPath(int frame) const {
  return regionsDir() / frameFileName(frame, "png");
}

bool AnnotationStore::hasMovement() const {
  std::error_code ec;
  return fs::exists(movementPath(), ec);
}

MovementDots AnnotationStore::readMovement(std::optional<cv::Size> frameSize) const {
  if (!hasMovement()) return {};
  return MovementDots::read(movementPath(), frameSize);
}

void AnnotationStore::writeMovement(const MovementDots& dots) const {
  createFolder(m_root);
  dots.write(movementPath());
}

std::vector<int> AnnotationStore::maskFrames() const {
  std::vector<int> out;
  std::error_code ec;
  if (!fs::is_directory(regionsDir(), ec)) return out;
  for (const auto& e : fs::directory_iterator(regionsDir())) {
    const std::string n = e.path().filename().string();
    if (n.size() < 5 || n.compare(n.size() - 4, 4, ".png") != 0) continue;
    const std::string digits = n.substr(0, n.size() - 4);
    if (digits.size() < 6 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    int f = 0;
    auto [p, err] = std::from_chars(digits.data(), digits.data() + digits.size(), f);
    if (err == std::errc()) out.push_back(f);
  }
  std::sort(out.begin(), out.end());
  return out;
}

cv::Mat AnnotationStore::readMask(int frame, cv::Size expected) const { return readRegionMask(maskPath(frame), expected); }

void AnnotationStore::writeMask(int frame, const cv::Mat& mask, int pngCompression, WriteDurability durability) const {
  createFolder(regionsDir());
  writeRegionMask(maskPath(frame), mask, pngCompression, durability);
}

}  // namespace digihead
