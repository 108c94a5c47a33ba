#include "pgrid/pgrid_set.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/enum_names.h"
#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/png_header.h"

namespace fs = std::filesystem;

namespace digihead {

constexpr EnumName<GridMode> kGridModeNames[] = {
    {GridMode::Thesis, "thesis"}, {GridMode::Single, "single"}, {GridMode::Shrink, "shrink"}};

std::string gridModeName(GridMode m) { return enumName(kGridModeNames, m); }

GridMode gridModeFromName(const std::string& name) {
  return enumFromName(kGridModeNames, name, "grid mode", "thesis, single or shrink");
}

std::vector<CellCounts> combineCells(const std::vector<CellCounts>& own, std::uint32_t ownFrames,
                                     const std::vector<CellCounts>& pooled, std::uint32_t pooledFrames, GridMode mode,
                                     std::uint32_t shrinkFrames) {
  switch (mode) {
    case GridMode::Thesis: return own;
    case GridMode::Single: return pooled;
    case GridMode::Shrink: {
      if (shrinkFrames == 0 || pooledFrames == 0) return own;
      if (ownFrames == 0) return pooled;
      std::vector<CellCounts> out(own.size());
      for (std::size_t i = 0; i < own.size(); ++i) {
        out[i].safe = own[i].safe * pooledFrames + pooled[i].safe * shrinkFrames;
        out[i].unsafe = own[i].unsafe * pooledFrames + pooled[i].unsafe * shrinkFrames;
        out[i].unannotated = own[i].unannotated * pooledFrames + pooled[i].unannotated * shrinkFrames;
      }
      return out;
    }
  }
  return own;
}

std::optional<MovementClass> servingClass(MovementClass c, const std::vector<bool>& hasFrames,
                                          const MovementClassifier& classifier) {
  const int n = classifier.classCount();
  const int ci = classifier.index(c);
  for (int d = 0; d < n; ++d) {
    // At equal distance prefer the candidate nearer Center, then the left one.
    int cand[2] = {ci - d, ci + d};
    const int mid = classifier.bandsPerSide();
    if (std::abs(cand[1] - mid) < std::abs(cand[0] - mid)) std::swap(cand[0], cand[1]);
    for (int k : cand)
      if (k >= 0 && k < n && hasFrames[static_cast<std::size_t>(k)]) return classifier.fromIndex(k);
  }
  return std::nullopt;
}

PGridSet::PGridSet(MovementClassifier::Options classes)
    : m_classifier(classes), m_grids(static_cast<std::size_t>(m_classifier.classCount())) {}

void PGridSet::add(MovementClass c, const cv::Mat& mask) {
  const int i = m_classifier.index(c);
  if (i < 0 || i >= m_classifier.classCount()) throw std::invalid_argument("movement class " + std::to_string(c) + " is out of range");
  // Check against the pooled grid first so that a mismatch leaves every grid unchanged.
  if (!m_pooled.empty() && mask.size() != m_pooled.size()) m_pooled.add(mask);  // throws the size message
  m_grids[static_cast<std::size_t>(i)].add(mask);
  m_pooled.add(mask);
}

void PGridSet::addGrid(MovementClass c, const ProbabilityGrid& g) {
  const int i = m_classifier.index(c);
  if (i < 0 || i >= m_classifier.classCount()) throw std::invalid_argument("movement class " + std::to_string(c) + " is out of range");
  if (g.empty()) return;
  if (!m_pooled.empty() && g.size() != m_pooled.size()) m_pooled.merge(g);  // throws the size message
  m_grids[static_cast<std::size_t>(i)].merge(g);
  m_pooled.merge(g);
}

const ProbabilityGrid& PGridSet::grid(MovementClass c) const {
  const int i = m_classifier.index(c);
  if (i < 0 || i >= m_classifier.classCount()) throw std::invalid_argument("movement class " + std::to_string(c) + " is out of range");
  return m_grids[static_cast<std::size_t>(i)];
}

std::optional<MovementClass> PGridSet::servingClass(MovementClass c) const {
  std::vector<bool> has(m_grids.size());
  for (std::size_t i = 0; i < m_grids.size(); ++i) has[i] = !m_grids[i].empty();
  return digihead::servingClass(c, has, m_classifier);
}

std::vector<CellCounts> PGridSet::effectiveCells(MovementClass c, int cell) const {
  if (empty()) return std::vector<CellCounts>(static_cast<std::size_t>(CellLayout{size(), cell}.count()));
  const std::vector<CellCounts> pooled = m_pooled.cellCounts(cell);
  if (m_mode == GridMode::Single) return pooled;
  const ProbabilityGrid& own = grid(c);
  if (m_mode == GridMode::Shrink && m_shrinkFrames > 0)
    return combineCells(own.cellCounts(cell), own.annotations(), pooled, m_pooled.annotations(), m_mode, m_shrinkFrames);
  return grid(*servingClass(c)).cellCounts(cell);
}

// ------------------------------------------------------------ file format

namespace {

void appendBlob(std::string& out, const std::vector<unsigned char>& bytes) {
  std::uint64_t n = bytes.size();
  unsigned char len[8];
  for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>(n >> (8 * i));
  out.append(reinterpret_cast<const char*>(len), 8);
  out.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// A uint32 plane as two lossless 16-bit PNGs (low and high halves): PNG's
// deflate shrinks the mostly-constant count planes to a few kB.
void appendPlane(std::string& out, const cv::Mat& counts) {
  cv::Mat lo(counts.size(), CV_16UC1), hi(counts.size(), CV_16UC1);
  for (int y = 0; y < counts.rows; ++y)
    for (int x = 0; x < counts.cols; ++x) {
      const auto v = static_cast<std::uint32_t>(counts.at<int>(y, x));
      lo.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(v & 0xffff);
      hi.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(v >> 16);
    }
  std::vector<unsigned char> buf;
  cv::imencode(".png", lo, buf, {cv::IMWRITE_PNG_COMPRESSION, 6});
  appendBlob(out, buf);
  cv::imencode(".png", hi, buf, {cv::IMWRITE_PNG_COMPRESSION, 6});
  appendBlob(out, buf);
}

class BlobReader {
 public:
  BlobReader(const std::string& data, std::size_t pos, std::string file) : m_data(data), m_pos(pos), m_file(std::move(file)) {}
  cv::Mat plane(cv::Size size, const std::string& what) {
    const cv::Mat lo = image(size, what), hi = image(size, what);
    if (lo.size() != size || hi.size() != size || lo.type() != CV_16UC1 || hi.type() != CV_16UC1)
      throw InputError(m_file, what, "count plane has the wrong size or type");
    cv::Mat out(size, CV_32SC1);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        out.at<int>(y, x) = static_cast<int>(static_cast<std::uint32_t>(lo.at<std::uint16_t>(y, x)) |
                                             (static_cast<std::uint32_t>(hi.at<std::uint16_t>(y, x)) << 16));
    return out;
  }
  bool atEnd() const { return m_pos == m_data.size(); }

 private:
  cv::Mat image(cv::Size size, const std::string& what) {
    if (m_data.size() - m_pos < 8) throw InputError(m_file, what, "file ends inside the grid data");
    std::uint64_t n = 0;
    for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(static_cast<unsigned char>(m_data[m_pos + static_cast<std::size_t>(i)])) << (8 * i);
    m_pos += 8;
    if (m_data.size() - m_pos < n) throw InputError(m_file, what, "file ends inside the grid data");
    std::vector<unsigned char> buf(m_data.begin() + static_cast<std::ptrdiff_t>(m_pos),
                                   m_data.begin() + static_cast<std::ptrdiff_t>(m_pos + n));
    m_pos += n;
    // Only a PNG of the header's size reaches the decoder (a forged plane could
    // be any format or claim gigapixels).
    const std::optional<cv::Size> stored = pngImageSize(buf);
    if (!stored) throw InputError(m_file, what, "count plane is not a readable PNG");
    if (*stored != size) throw InputError(m_file, what, "count plane has the wrong size or type");
    cv::Mat m = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
    if (m.empty()) throw InputError(m_file, what, "count plane is not a readable PNG");
    return m;
  }
  const std::string& m_data;
  std::size_t m_pos;
  std::string m_file;
};

}  // namespace

void PGridSet::save(const fs::path& path) const {
  nlohmann::json h;
  h["format"] = kFormatName;
  h["version"] = kFormatVersion;
  h["width"] = size().width;
  h["height"] = size().height;
  h["mode"] = gridModeName(m_mode);
  h["shrink_frames"] = m_shrinkFrames;
  const auto& o = m_classifier.options();
  h["classes"] = {{"centre_width", o.centreWidth}, {"side_width", o.sideWidth}, {"bands_per_side", o.bandsPerSide},
                  {"reference_width", o.referenceWidth}};
  nlohmann::json grids = nlohmann::json::array();
  std::string payload;
  for (std::size_t i = 0; i < m_grids.size(); ++i) {
    if (m_grids[i].empty()) continue;
    grids.push_back({{"class", m_classifier.name(m_classifier.fromIndex(static_cast<int>(i)))},
                     {"annotations", m_grids[i].annotations()}});
    appendPlane(payload, m_grids[i].safeCounts());
    appendPlane(payload, m_grids[i].unsafeCounts());
  }
  h["grids"] = grids;
  std::string out = std::string(kFormatName) + "\n" + h.dump() + "\n" + payload;
  writeFileAtomically(path, out);
}

PGridSet PGridSet::load(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the grid file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  const std::string file = path.string();
  const std::size_t nl1 = data.find('\n');
  if (nl1 == std::string::npos || data.compare(0, nl1, kFormatName) != 0)
    throw InputError(file, "line 1", std::string("not a grid file (expected '") + kFormatName + "')");
  const std::size_t nl2 = data.find('\n', nl1 + 1);
  if (nl2 == std::string::npos) throw InputError(file, "line 2", "missing header");
  nlohmann::json h;
  try {
    h = nlohmann::json::parse(data.substr(nl1 + 1, nl2 - nl1 - 1));
  } catch (const std::exception& e) {
    throw InputError(file, "line 2", std::string("header is not JSON: ") + e.what());
  }
  auto key = [&](const char* k) -> const nlohmann::json& {
    if (!h.contains(k)) throw InputError(file, std::string("header key '") + k + "'", "missing");
    return h[k];
  };
  try {
    const int version = key("version").get<int>();
    if (version != kFormatVersion)
      throw InputError(file, "header key 'version'", "version " + std::to_string(version) + " is not supported (this build reads " +
                                                         std::to_string(kFormatVersion) + ")");
    const cv::Size size(key("width").get<int>(), key("height").get<int>());
    if (size.width <= 0 || size.height <= 0) throw InputError(file, "header key 'width'", "size must be positive");
    if (size.width > 32768 || size.height > 32768 || size.area() > (1 << 26))
      throw InputError(file, "header key 'width'", "size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                                       " is larger than any frame (at most 32768 a side, 2^26 pixels)");
    const auto& c = key("classes");
    MovementClassifier::Options o;
    o.centreWidth = c.at("centre_width").get<double>();
    o.sideWidth = c.at("side_width").get<double>();
    o.bandsPerSide = c.at("bands_per_side").get<int>();
    o.referenceWidth = c.at("reference_width").get<double>();
    if (o.bandsPerSide < 1 || o.bandsPerSide > 64 || !(o.centreWidth > 0) || !(o.sideWidth > 0) || !(o.referenceWidth > 0))
      throw InputError(file, "header key 'classes'", "band widths must be positive and bands_per_side 1 to 64");
    PGridSet set(o);
    try {
      set.setMode(gridModeFromName(key("mode").get<std::string>()), key("shrink_frames").get<std::uint32_t>());
    } catch (const std::invalid_argument& e) {
      throw InputError(file, "header key 'mode'", e.what());
    }
    BlobReader blobs(data, nl2 + 1, file);
    for (const auto& g : key("grids")) {
      const std::string name = g.at("class").get<std::string>();
      MovementClass mc;
      try {
        mc = set.m_classifier.fromName(name);
      } catch (const std::invalid_argument&) {
        throw InputError(file, "grid '" + name + "'", "unknown movement class");
      }
      ProbabilityGrid grid;
      cv::Mat s = blobs.plane(size, "grid '" + name + "' safe counts");
      cv::Mat u = blobs.plane(size, "grid '" + name + "' unsafe counts");
      try {
        grid.setCounts(size, g.at("annotations").get<std::uint32_t>(), std::move(s), std::move(u));
      } catch (const std::invalid_argument& e) {
        throw InputError(file, "grid '" + name + "'", e.what());
      }
      set.m_grids[static_cast<std::size_t>(set.m_classifier.index(mc))] = grid;
      set.m_pooled.merge(grid);
    }
    if (!blobs.atEnd()) throw InputError(file, "end of file", "unexpected data after the last grid");
    return set;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "header", e.what());
  }
}

cv::Mat renderValues(const cv::Mat& values) {
  cv::Mat out(values.size(), CV_8UC3);
  for (int y = 0; y < values.rows; ++y)
    for (int x = 0; x < values.cols; ++x) {
      const double v = values.at<double>(y, x);
      cv::Vec3b& p = out.at<cv::Vec3b>(y, x);
      if (std::isnan(v)) {
        p = {0, 0, 0};
      } else {
        p[0] = static_cast<unsigned char>(std::lround(255 * v));
        p[1] = 0;
        p[2] = static_cast<unsigned char>(std::lround(255 * (1 - v)));
      }
    }
  return out;
}

cv::Mat confidenceImage(const cv::Mat& values) {
  cv::Mat out(values.size(), CV_8UC1);
  for (int y = 0; y < values.rows; ++y)
    for (int x = 0; x < values.cols; ++x) {
      const double v = values.at<double>(y, x);
      out.at<unsigned char>(y, x) = std::isnan(v) ? 0 : static_cast<unsigned char>(std::lround(255 * v));
    }
  return out;
}

}  // namespace digihead
