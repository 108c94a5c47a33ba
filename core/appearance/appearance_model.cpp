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

#include <opencv2/imgproc.hpp>

namespace digihead {

const char* appearanceLearnerName(AppearanceLearner l) { return l == AppearanceLearner::Boosted ? "boosted" : "forest"; }

AppearanceLearner parseAppearanceLearner(const std::string& name) {
  if (name == "forest") return AppearanceLearner::Forest;
  if (name == "boosted") return AppearanceLearner::Boosted;
  throw std::invalid_argument("unknown learner '" + name + "' (forest or boosted)");
}

AppearanceModel AppearanceModel::train(const AppearanceSamples& samples, const AppearancePrior& prior,
                                       const AppearanceOptions& options, const JobControl& job) {
  if (samples.featureCount() != options.features.size())
    throw std::invalid_argument("appearance: samples have the wrong feature count");
  AppearanceModel m;
  m.m_block = options.block;
  m.m_features = options.features;
  if (options.smoothRadius < 0 || options.smoothRadius > 8) throw std::invalid_argument("appearance: smoothing radius must be 0-8");
  m.m_smooth = options.smoothRadius;
  if (options.usePrior && prior.frameSize().area() > 0) {
    if (prior.block() != options.block) throw std::invalid_argument("appearance: prior block size differs from the options'");
    m.m_frame = prior.frameSize();
    m.m_classifier = prior.classifier();
    for (int i = 0; i < m.m_classifier.classCount(); ++i) m.m_prior.push_back(prior.values(m.m_classifier.fromIndex(i)));
  }
  const cv::Mat x = samples.matrix();
  const std::vector<std::uint8_t> y = samples.labels();
  const auto fitLearner = [&](AppearanceModel& into, const cv::Mat& rows, const std::vector<std::uint8_t>& labels) {
    if (options.learner == AppearanceLearner::Boosted) {
      BoostedTrees::Options bo = options.boosted;
      bo.seed = options.forest.seed;
      into.m_boosted = BoostedTrees::train(rows, labels, bo, job);
    } else {
      into.m_forest = RandomForest::train(rows, labels, options.forest, job);
    }
  };
  fitLearner(m, x, y);
  if (!options.calibrate) return m;

  // Out of fold: the frames (groups) split by position; each fold scored by a
  // learner trained on the others, so the fit sees scores of unseen frames.
  const int folds = options.calibrationFolds;
  if (folds < 2) throw std::invalid_argument("appearance: calibration needs at least 2 folds");
  const std::vector<int> groups = samples.groups();
  const std::vector<float> priors = samples.priors();
  const double weight[2] = {static_cast<double>(samples.offered(0)) / static_cast<double>(std::max<std::size_t>(1, samples.unsafeCount())),
                            static_cast<double>(samples.offered(1)) / static_cast<double>(std::max<std::size_t>(1, samples.safeCount()))};
  std::vector<CalibrationPoint> points;
  for (int k = 0; k < folds; ++k) {
    std::vector<int> in, out;
    for (int i = 0; i < x.rows; ++i) (groups[static_cast<std::size_t>(i)] % folds == k ? out : in).push_back(i);
    std::vector<std::uint8_t> yin;
    bool both[2] = {false, false};
    for (int i : in) {
      yin.push_back(y[static_cast<std::size_t>(i)]);
      both[y[static_cast<std::size_t>(i)]] = true;
    }
    if (out.empty() || !both[0] || !both[1]) continue;
    cv::Mat xin(static_cast<int>(in.size()), x.cols, CV_32FC1), xout(static_cast<int>(out.size()), x.cols, CV_32FC1);
    for (std::size_t r = 0; r < in.size(); ++r) x.row(in[r]).copyTo(xin.row(static_cast<int>(r)));
    for (std::size_t r = 0; r < out.size(); ++r) x.row(out[r]).copyTo(xout.row(static_cast<int>(r)));
    AppearanceModel fold;
    fold.m_features = m.m_features;
    fitLearner(fold, xin, yin);
    std::vector<float> scores(out.size());
    fold.learnerRows(xout.ptr<float>(), out.size(), scores.data());
    for (std::size_t r = 0; r < out.size(); ++r) {
      const auto i = static_cast<std::size_t>(out[r]);
      points.push_back({scores[r], priors[i], y[i], weight[y[i]]});
    }
  }
  bool labels[2] = {false, false};
  for (const CalibrationPoint& p : points) labels[p.label] = true;
  if (labels[0] && labels[1]) m.m_calibration = fitCalibration(points, folds);
  return m;
}

cv::Mat AppearanceModel::prior(MovementClass c) const {
  if (m_prior.empty()) return {};
  const int i = m_classifier.index(c);
  if (i < 0 || i >= m_classifier.classCount()) throw std::invalid_argument("appearance: unknown class");
  return m_prior[static_cast<std::size_t>(i)];
}

void AppearanceModel::learnerRows(const float* rows, std::size_t count, float* out) const {
  const auto stride = static_cast<std::size_t>(m_features.size());
  if (m_boosted.empty()) m_forest.predictRows(rows, count, stride, out);
  else m_boosted.predictRows(rows, count, stride, out);
}

cv::Mat AppearanceModel::rawScores(const cv::Mat& bgr, MovementClass c) const {
  if (empty()) throw std::invalid_argument("appearance: the model is not trained");
  if (!m_prior.empty() && bgr.size() != m_frame)
    throw std::invalid_argument("appearance: frame is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                                ", the model was trained on " + std::to_string(m_frame.width) + "x" +
                                std::to_string(m_frame.height));
  const cv::Mat features = BlockFeatures::compute(bgr, m_block, prior(c), m_features);
  const CellLayout layout{bgr.size(), m_block};
  cv::Mat out(layout.rows(), layout.cols(), CV_32FC1);
  learnerRows(features.ptr<float>(), static_cast<std::size_t>(features.rows), out.ptr<float>());
  return out;
}

cv::Mat AppearanceModel::smoothed(const cv::Mat& blocks) const {
  if (m_smooth == 0) return blocks;
  // Mean over the (2r+1)² blocks around each, clipped at the frame's edge (not
  // reflected: a border block's mean is over the blocks that exist).
  const cv::Size k(2 * m_smooth + 1, 2 * m_smooth + 1);
  cv::Mat sum, count, out;
  cv::boxFilter(blocks, sum, CV_32F, k, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(cv::Mat(blocks.size(), CV_32F, cv::Scalar(1)), count, CV_32F, k, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::divide(sum, count, out);
  return out;
}

cv::Mat AppearanceModel::predict(const cv::Mat& bgr, MovementClass c) const {
  cv::Mat raw = rawScores(bgr, c);
  if (m_calibration.fitted)
    for (auto it = raw.begin<float>(); it != raw.end<float>(); ++it) *it = m_calibration.applyClassifier(*it);
  return smoothed(raw);
}

AppearanceModel::Confidences AppearanceModel::predictBoth(const cv::Mat& bgr, MovementClass c, const cv::Mat& gridValues) const {
  const cv::Mat raw = rawScores(bgr, c);
  const cv::Mat grid = gridValues.empty() ? prior(c) : gridValues;
  if (!grid.empty() && (grid.type() != CV_32FC1 || grid.size() != raw.size()))
    throw std::invalid_argument("grid values must be CV_32FC1 of the model's block layout");
  cv::Mat cls(raw.size(), CV_32FC1), comb(raw.size(), CV_32FC1);
  for (int y = 0; y < raw.rows; ++y) {
    const float* r = raw.ptr<float>(y);
    float* a = cls.ptr<float>(y);
    float* b = comb.ptr<float>(y);
    const float* g = grid.empty() ? nullptr : grid.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) {
      a[x] = m_calibration.applyClassifier(r[x]);
      b[x] = g ? m_calibration.applyCombined(r[x], g[x]) : a[x];
    }
  }
  return {smoothed(cls), smoothed(comb)};
}

// ------------------------------------------------------------ file format

void AppearanceModel::save(const std::filesystem::path& path) const {
  std::string out = std::string(kFormatName) + " " + std::to_string(kFormatVersion) + "\n";
  binary_io::put<std::int32_t>(out, m_block);
  binary_io::put<std::int32_t>(out, m_features.size());
  for (const std::string& n : m_features.names()) {
    binary_io::put<std::int32_t>(out, static_cast<std::int32_t>(n.size()));
    out += n;
  }
  binary_io::put<std::int32_t>(out, m_boosted.empty() ? 0 : 1);
  binary_io::put<std::int32_t>(out, m_smooth);
  binary_io::put<std::int32_t>(out, m_calibration.fitted ? m_calibration.folds : 0);
  for (double v : m_calibration.classifier) binary_io::put<double>(out, v);
  for (double v : m_calibration.combined) binary_io::put<double>(out, v);
  binary_io::put<std::uint64_t>(out, m_calibration.samples);
  binary_io::put<std::int32_t>(out, m_frame.width);
  binary_io::put<std::int32_t>(out, m_frame.height);
  const MovementClassifier::Options& co = m_classifier.options();
  binary_io::put<double>(out, co.centreWidth);
  binary_io::put<double>(out, co.sideWidth);
  binary_io::put<std::int32_t>(out, co.bandsPerSide);
  binary_io::put<double>(out, co.referenceWidth);
  binary_io::put<std::int32_t>(out, static_cast<std::int32_t>(m_prior.size()));
  for (const cv::Mat& p : m_prior) out.append(reinterpret_cast<const char*>(p.ptr<float>()), p.total() * sizeof(float));
  if (m_boosted.empty()) m_forest.serialise(out);
  else m_boosted.serialise(out);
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
  if (version != std::to_string(kFormatVersion) && version != "1")
    throw InputError(path.string(), "header",
                     "appearance model version " + version + "; this build reads version " + std::to_string(kFormatVersion));
  std::size_t pos = nl + 1;
  AppearanceModel m;
  try {
    m.m_block = binary_io::get<std::int32_t>(data, pos);
    const std::int32_t features = binary_io::get<std::int32_t>(data, pos);
    if (m.m_block < 1 || m.m_block > 64) throw std::runtime_error("block size out of range");
    bool boosted = false;
    if (version == "1") {
      if (features != BlockFeatures::kCount)
        throw std::runtime_error(std::to_string(features) + " features; version 1 has " + std::to_string(BlockFeatures::kCount));
    } else {
      if (features < 1 || features > static_cast<std::int32_t>(FeatureColumn::Count))
        throw std::runtime_error("feature count " + std::to_string(features) + " out of range");
      std::vector<std::string> names;
      for (std::int32_t i = 0; i < features; ++i) {
        const std::int32_t len = binary_io::get<std::int32_t>(data, pos);
        if (len < 1 || len > 64 || static_cast<std::size_t>(len) > data.size() - pos) throw std::runtime_error("bad feature name");
        names.push_back(data.substr(pos, static_cast<std::size_t>(len)));
        pos += static_cast<std::size_t>(len);
      }
      try {
        m.m_features = FeatureSet::fromNames(names);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(e.what());
      }
      const std::int32_t learner = binary_io::get<std::int32_t>(data, pos);
      if (learner != 0 && learner != 1) throw std::runtime_error("unknown learner " + std::to_string(learner));
      boosted = learner == 1;
      m.m_smooth = binary_io::get<std::int32_t>(data, pos);
      if (m.m_smooth < 0 || m.m_smooth > 8) throw std::runtime_error("smoothing radius out of range");
      const std::int32_t folds = binary_io::get<std::int32_t>(data, pos);
      if (folds < 0 || folds == 1 || folds > 100) throw std::runtime_error("calibration folds out of range");
      m.m_calibration.fitted = folds > 0;
      m.m_calibration.folds = folds;
      for (double& v : m.m_calibration.classifier) v = binary_io::get<double>(data, pos);
      for (double& v : m.m_calibration.combined) v = binary_io::get<double>(data, pos);
      m.m_calibration.samples = binary_io::get<std::uint64_t>(data, pos);
      for (double v : m.m_calibration.classifier)
        if (!std::isfinite(v)) throw std::runtime_error("calibration coefficient is not finite");
      for (double v : m.m_calibration.combined)
        if (!std::isfinite(v)) throw std::runtime_error("calibration coefficient is not finite");
    }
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
    const int learnerFeatures = boosted ? (m.m_boosted = BoostedTrees::deserialise(data, pos)).featureCount()
                                        : (m.m_forest = RandomForest::deserialise(data, pos)).featureCount();
    if (learnerFeatures != m.m_features.size()) throw std::runtime_error("the learner's feature count differs from the model's");
    if (data.compare(pos, std::string::npos, "end\n") != 0)
      throw std::runtime_error(data.size() - pos < 4 ? "truncated at byte " + std::to_string(data.size())
                                                     : "unexpected bytes after the forest");
  } catch (const std::runtime_error& e) {
    throw InputError(path.string(), "byte " + std::to_string(pos), e.what());
  }
  return m;
}

bool AppearanceModel::operator==(const AppearanceModel& o) const {
  if (m_calibration.fitted != o.m_calibration.fitted || m_calibration.classifier != o.m_calibration.classifier ||
      m_calibration.combined != o.m_calibration.combined)
    return false;
  if (m_block != o.m_block || m_smooth != o.m_smooth || m_frame != o.m_frame || m_prior.size() != o.m_prior.size() || !(m_features == o.m_features) ||
      !(m_forest == o.m_forest) || !(m_boosted == o.m_boosted))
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
