#include "appearance/appearance_model.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "appearance/binary_io.h"
#include "appearance/block_features.h"
#include "common/error.h"
#include "drive/atomic_file.h"
#include "pgrid/probability_grid.h"

namespace digihead {

AppearanceModel AppearanceModel::train(const AppearanceSamples& samples, const AppearancePrior& prior,
                                       const AppearanceOptions& options, const JobControl& job) {
  if (samples.featureCount() != BlockFeatures::kCount) throw std::invalid_argument("appearance: samples have the wrong feature count");
  AppearanceModel m;
  m.m_block = options.block;
  if (options.usePrior && prior.frameSize().area() > 0) {
    if (prior.block() != options.block) throw std::invalid_argument("appearance: prior block size differs from the options'");
    m.m_frame = prior.frameSize();
    m.m_classifier = prior.classifier();
    for (int i = 0; i < m.m_classifier.classCount(); ++i) m.m_prior.push_back(prior.values(m.m_classifier.fromIndex(i)));
  }
  m.m_forest = RandomForest::train(samples.matrix(), samples.labels(), options.forest, job);
  return m;
}

cv::Mat AppearanceModel::prior(MovementClass c) const {
  if (m_prior.empty()) return {};
  const int i = m_classifier.index(c);
  if (i < 0 || i >= m_classifier.classCount()) throw std::invalid_argument("appearance: unknown class");
  return m_prior[static_cast<std::size_t>(i)];
}

cv::Mat AppearanceModel::predict(const cv::Mat& bgr, MovementClass c) const {
  if (empty()) throw std::invalid_argument("appearance: the model is not trained");
  if (!m_prior.empty() && bgr.size() != m_frame)
    throw std::invalid_argument("appearance: frame is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                                ", the model was trained on " + std::to_string(m_frame.width) + "x" +
                                std::to_string(m_frame.height));
  const cv::Mat features = BlockFeatures::compute(bgr, m_block, prior(c));
  const CellLayout layout{bgr.size(), m_block};
  cv::Mat out(layout.rows(), layout.cols(), CV_32FC1);
  m_forest.predictRows(features.ptr<float>(), static_cast<std::size_t>(features.rows), BlockFeatures::kCount, out.ptr<float>());
  return out;
}

// ------------------------------------------------------------ file format

void AppearanceModel::save(const std::filesystem::path& path) const {
  std::string out = std::string(kFormatName) + " " + std::to_string(kFormatVersion) + "\n";
  binary_io::put<std::int32_t>(out, m_block);
  binary_io::put<std::int32_t>(out, BlockFeatures::kCount);
  binary_io::put<std::int32_t>(out, m_frame.width);
  binary_io::put<std::int32_t>(out, m_frame.height);
  const MovementClassifier::Options& co = m_classifier.options();
  binary_io::put<double>(out, co.centreWidth);
  binary_io::put<double>(out, co.sideWidth);
  binary_io::put<std::int32_t>(out, co.bandsPerSide);
  binary_io::put<double>(out, co.referenceWidth);
  binary_io::put<std::int32_t>(out, static_cast<std::int32_t>(m_prior.size()));
  for (const cv::Mat& p : m_prior) out.append(reinterpret_cast<const char*>(p.ptr<float>()), p.total() * sizeof(float));
  m_forest.serialise(out);
  out += "end\n";
  writeFileAtomically(path, std::string_view(out));
}

AppearanceModel AppearanceModel::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the appearance model");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  const std::size_t nl = data.find('\n');
  const std::string header = data.substr(0, nl == std::string::npos ? std::min<std::size_t>(data.size(), 64) : nl);
  const std::string expected = std::string(kFormatName) + " ";
  if (nl == std::string::npos || header.rfind(expected, 0) != 0)
    throw InputError(path.string(), "header", "not an appearance model (expected '" + expected + "<version>')");
  const std::string version = header.substr(expected.size());
  if (version != std::to_string(kFormatVersion))
    throw InputError(path.string(), "header",
                     "appearance model version " + version + "; this build reads version " + std::to_string(kFormatVersion));
  std::size_t pos = nl + 1;
  AppearanceModel m;
  try {
    m.m_block = binary_io::get<std::int32_t>(data, pos);
    const std::int32_t features = binary_io::get<std::int32_t>(data, pos);
    if (m.m_block < 1 || m.m_block > 64) throw std::runtime_error("block size out of range");
    if (features != BlockFeatures::kCount)
      throw std::runtime_error(std::to_string(features) + " features; this build computes " + std::to_string(BlockFeatures::kCount));
    m.m_frame.width = binary_io::get<std::int32_t>(data, pos);
    m.m_frame.height = binary_io::get<std::int32_t>(data, pos);
    if (m.m_frame.width < 0 || m.m_frame.height < 0 || m.m_frame.width > 20000 || m.m_frame.height > 20000)
      throw std::runtime_error("frame size out of range");
    MovementClassifier::Options co;
    co.centreWidth = binary_io::get<double>(data, pos);
    co.sideWidth = binary_io::get<double>(data, pos);
    co.bandsPerSide = binary_io::get<std::int32_t>(data, pos);
    co.referenceWidth = binary_io::get<double>(data, pos);
    if (!(co.centreWidth > 0) || !(co.sideWidth > 0) || co.bandsPerSide < 1 || co.bandsPerSide > 100 || !(co.referenceWidth > 0))
      throw std::runtime_error("class bands out of range");
    m.m_classifier = MovementClassifier(co);
    const std::int32_t priors = binary_io::get<std::int32_t>(data, pos);
    if (priors != 0 && (priors != m.m_classifier.classCount() || m.m_frame.area() == 0))
      throw std::runtime_error("prior count " + std::to_string(priors) + " does not match the classes");
    const CellLayout layout{m.m_frame, m.m_block};
    for (std::int32_t i = 0; i < priors; ++i) {
      cv::Mat p(layout.rows(), layout.cols(), CV_32FC1);
      const std::size_t bytes = p.total() * sizeof(float);
      if (data.size() - pos < bytes) throw std::runtime_error("truncated at byte " + std::to_string(data.size()));
      std::memcpy(p.ptr<float>(), data.data() + pos, bytes);
      pos += bytes;
      for (const float v : cv::Mat_<float>(p))
        if (!(v >= 0 && v <= 1)) throw std::runtime_error("prior value out of [0, 1]");
      m.m_prior.push_back(p);
    }
    m.m_forest = RandomForest::deserialise(data, pos);
    if (m.m_forest.featureCount() != BlockFeatures::kCount) throw std::runtime_error("forest feature count differs");
    if (data.compare(pos, std::string::npos, "end\n") != 0)
      throw std::runtime_error(data.size() - pos < 4 ? "truncated at byte " + std::to_string(data.size())
                                                     : "unexpected bytes after the forest");
  } catch (const std::runtime_error& e) {
    throw InputError(path.string(), "byte " + std::to_string(pos), e.what());
  }
  return m;
}

bool AppearanceModel::operator==(const AppearanceModel& o) const {
  if (m_block != o.m_block || m_frame != o.m_frame || m_prior.size() != o.m_prior.size() || !(m_forest == o.m_forest))
    return false;
  const auto& a = m_classifier.options();
  const auto& b = o.m_classifier.options();
  if (a.centreWidth != b.centreWidth || a.sideWidth != b.sideWidth || a.bandsPerSide != b.bandsPerSide ||
      a.referenceWidth != b.referenceWidth)
    return false;
  for (std::size_t i = 0; i < m_prior.size(); ++i)
    if (std::memcmp(m_prior[i].ptr<float>(), o.m_prior[i].ptr<float>(), m_prior[i].total() * sizeof(float)) != 0) return false;
  return true;
}

}  // namespace digihead
