#include "accel/accel_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "common/error.h"
#include "drive/json_file.h"
#include "drive/atomic_file.h"

namespace digihead {

std::string accelLearnerName(AccelLearner l) { return l == AccelLearner::LeastSquares ? "lsq" : "tree"; }

AccelLearner accelLearnerFromName(const std::string& name) {
  if (name == "lsq") return AccelLearner::LeastSquares;
  if (name == "tree") return AccelLearner::DecisionTree;
  throw std::invalid_argument("unknown accelerometer learner '" + name + "' (known: lsq, tree)");
}

namespace {

struct StackedRows {
  Eigen::MatrixXd x;
  Eigen::VectorXd shiftRef;             ///< shift in px of a reference-width frame
  std::vector<MovementClass> classes;
};

StackedRows stack(const std::vector<AccelSampleSet>& sets, const MovementClassifier& classifier) {
  Eigen::Index rows = 0, cols = -1;
  for (const auto& s : sets) {
    rows += s.features.rows();
    if (s.features.rows() > 0) {
      if (cols >= 0 && cols != s.features.cols()) throw std::invalid_argument("accelerometer sets have different features");
      cols = s.features.cols();
    }
  }
  if (rows == 0) throw std::invalid_argument("no accelerometer training rows (no gold frame has a feature row)");
  StackedRows r;
  r.x.resize(rows, cols);
  r.shiftRef.resize(rows);
  Eigen::Index at = 0;
  const double ref = classifier.options().referenceWidth;
  for (const auto& s : sets) {
    if (s.features.rows() == 0) continue;
    r.x.middleRows(at, s.features.rows()) = s.features;
    const double toRef = s.frameWidth > 0 ? ref / s.frameWidth : 1.0;
    r.shiftRef.segment(at, s.features.rows()) = s.shiftPx * toRef;
    for (Eigen::Index i = 0; i < s.features.rows(); ++i) r.classes.push_back(classifier.classify(s.shiftPx(i), s.frameWidth));
    at += s.features.rows();
  }
  return r;
}

// Middle of a class's band, in px of a frame `width` px wide.
double classCentreShift(const MovementClassifier& c, MovementClass k, int width) {
  if (k == 0) return 0;
  const auto& o = c.options();
  const double scale = width > 0 ? width / o.referenceWidth : 1.0;
  const int band = k < 0 ? -k : k;
  const double mid = (o.centreWidth / 2 + (band - 0.5) * o.sideWidth) * scale;
  return k < 0 ? -mid : mid;
}

}  // namespace

AccelModel AccelModel::train(const std::vector<AccelSampleSet>& sets, const AccelTrainingOptions& options) {
  AccelModel m;
  m.m_o = options;
  const MovementClassifier classifier(options.classes);
  const StackedRows r = stack(sets, classifier);
  if (options.learner == AccelLearner::LeastSquares) m.m_lsq = LeastSquaresModel::fit(r.x, r.shiftRef, options.leastSquares);
  else m.m_tree = DecisionTreeModel::fit(r.x, r.classes, options.tree);
  return m;
}

MovementEstimate AccelModel::estimate(int frame, std::span<const double> row, int frameWidth) const {
  MovementEstimate e;
  e.frame = frame;
  const MovementClassifier c(m_o.classes);
  if (m_lsq) {
    const double toFrame = frameWidth > 0 ? frameWidth / m_o.classes.referenceWidth : 1.0;
    e.shiftX = m_lsq->predict(row) * toFrame;
  } else {
    e.shiftX = classCentreShift(c, m_tree->predict(row), frameWidth);
  }
  e.confidence = kAccelConfidence;
  return e;
}

std::vector<MovementEstimate> AccelModel::estimate(const AccelSampleSet& set) const {
  std::vector<MovementEstimate> out;
  out.reserve(set.frames.size());
  std::vector<double> row(static_cast<std::size_t>(set.features.cols()));
  for (std::size_t i = 0; i < set.frames.size(); ++i) {
    Eigen::Map<Eigen::RowVectorXd>(row.data(), set.features.cols()) = set.features.row(static_cast<Eigen::Index>(i));
    out.push_back(estimate(set.frames[i], row, set.frameWidth));
  }
  return out;
}

std::vector<MovementEstimate> AccelModel::estimate(const AccelFeatureStream& stream, const std::vector<int>& frames,
                                                   int frameWidth) const {
  if (stream.options().wide != m_o.features.wide || stream.options().smoothWindow != m_o.features.smoothWindow)
    throw std::invalid_argument("accelerometer model: the stream's feature options differ from the model's");
  std::vector<MovementEstimate> out;
  out.reserve(frames.size());
  std::vector<double> row(stream.features().count());
  for (int f : frames) {
    if (!stream.ready(f)) {
      MovementEstimate e;
      e.frame = f;
      e.flags = kNoEstimate;
      out.push_back(e);
      continue;
    }
    stream.row(f, row);
    out.push_back(estimate(f, row, frameWidth));
  }
  return out;
}

nlohmann::json AccelModel::toJson() const {
  const AccelFeatures features(AccelFeatures::Options{m_o.features.wide});
  nlohmann::json j = {
      {"format", kFormatName},
      {"version", kFormatVersion},
      {"learner", accelLearnerName(m_o.learner)},
      {"features",
       {{"wide", m_o.features.wide},
        {"smooth_window", m_o.features.smoothWindow},
        {"block_size", m_o.features.blockSize},
        {"names", features.names()}}},
      {"classes",
       {{"centre_width", m_o.classes.centreWidth},
        {"side_width", m_o.classes.sideWidth},
        {"bands_per_side", m_o.classes.bandsPerSide},
        {"reference_width", m_o.classes.referenceWidth}}},
      {"training", m_provenance},
  };
  if (m_lsq) j["least_squares"] = m_lsq->toJson();
  if (m_tree) {
    j["tree"] = {{"max_depth", m_tree->options().maxDepth},
                 {"min_sample_count", m_tree->options().minSampleCount},
                 {"opencv_yaml", m_tree->serialise()}};
  }
  return j;
}

AccelModel AccelModel::fromJson(const nlohmann::json& j, const std::string& name) {
  const auto fail = [&](const std::string& key, const std::string& what) { return InputError(name, "key '" + key + "'", what); };
  requireFormatAndVersion(j, name, kFormatName, kFormatVersion, "an accelerometer model");
  AccelModel m;
  try {
    m.m_o.learner = accelLearnerFromName(j.at("learner").get<std::string>());
    const auto& f = j.at("features");
    m.m_o.features.wide = f.at("wide").get<bool>();
    m.m_o.features.smoothWindow = f.at("smooth_window").get<int>();
    m.m_o.features.blockSize = f.at("block_size").get<int>();
    const auto& c = j.at("classes");
    m.m_o.classes.centreWidth = c.at("centre_width").get<double>();
    m.m_o.classes.sideWidth = c.at("side_width").get<double>();
    m.m_o.classes.bandsPerSide = c.at("bands_per_side").get<int>();
    m.m_o.classes.referenceWidth = c.at("reference_width").get<double>();
    (void)MovementClassifier(m.m_o.classes);
    if (m.m_o.classes.bandsPerSide > 64) throw std::invalid_argument("bands_per_side must be 1 to 64");
    if (m.m_o.features.smoothWindow < 0 || m.m_o.features.blockSize < 1) throw std::invalid_argument("bad feature options");
  } catch (const std::exception& e) {
    throw fail("learner/features/classes", e.what());
  }
  // The feature list is part of the contract: a model is only applied to the
  // very features it was trained on.
  const AccelFeatures features(AccelFeatures::Options{m.m_o.features.wide});
  if (!j["features"].contains("names") || j["features"]["names"] != nlohmann::json(features.names()))
    throw fail("features.names", "the model's feature list differs from this build's");
  try {
    if (m.m_o.learner == AccelLearner::LeastSquares) {
      m.m_lsq = LeastSquaresModel::fromJson(j.at("least_squares"), features.count());
      m.m_o.leastSquares.ridge = j["least_squares"].value("ridge", 0.0);
    } else {
      m.m_tree = DecisionTreeModel::deserialise(j.at("tree").at("opencv_yaml").get<std::string>());
      if (m.m_tree->featureCount() != static_cast<int>(features.count()))
        throw std::invalid_argument("decision tree: feature_count " + std::to_string(m.m_tree->featureCount()) +
                                    " differs from the model's " + std::to_string(features.count()) + " features");
      m.m_o.tree = m.m_tree->options();
    }
  } catch (const std::exception& e) {
    throw fail(m.m_o.learner == AccelLearner::LeastSquares ? "least_squares" : "tree", e.what());
  }
  m.m_provenance = j.value("training", nlohmann::json::object());
  return m;
}

void AccelModel::save(const std::filesystem::path& path) const { writeFileAtomically(path, toJson().dump(1) + "\n"); }

AccelModel AccelModel::load(const std::filesystem::path& path) {
  return fromJson(readJsonFile(path, "accelerometer model"), path.string());
}

AccelValidation validateAccel(const AccelSampleSet& set, const AccelTrainingOptions& options, const CrossValidationOptions& cv) {
  AccelValidation v;
  const auto rows = static_cast<std::size_t>(set.features.rows());
  if (rows == 0) return v;
  const AccelModel all = AccelModel::train({set}, options);
  v.training = all.estimate(set);
  v.crossValidated.resize(rows);
  if (rows < 2) {
    v.crossValidated = v.training;
    for (auto& e : v.crossValidated) {
      e.shiftX = std::numeric_limits<double>::quiet_NaN();
      e.flags = kNoEstimate;
    }
    return v;
  }
  CrossValidationOptions o = cv;
  o.folds = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(cv.folds), rows));
  const std::vector<int> fold = assignFolds(rows, o);
  for (int k = 0; k < o.folds; ++k) {
    AccelSampleSet trainSet, testSet;
    trainSet.drive = testSet.drive = set.drive;
    trainSet.frameWidth = testSet.frameWidth = set.frameWidth;
    std::vector<Eigen::Index> trainIdx, testIdx;
    for (std::size_t i = 0; i < rows; ++i) (fold[i] == k ? testIdx : trainIdx).push_back(static_cast<Eigen::Index>(i));
    if (testIdx.empty()) continue;
    trainSet.features = set.features(trainIdx, Eigen::all);
    trainSet.shiftPx = set.shiftPx(trainIdx);
    testSet.features = set.features(testIdx, Eigen::all);
    for (auto i : trainIdx) trainSet.frames.push_back(set.frames[static_cast<std::size_t>(i)]);
    for (auto i : testIdx) testSet.frames.push_back(set.frames[static_cast<std::size_t>(i)]);
    const AccelModel m = AccelModel::train({trainSet}, options);
    const auto est = m.estimate(testSet);
    for (std::size_t t = 0; t < testIdx.size(); ++t) v.crossValidated[static_cast<std::size_t>(testIdx[t])] = est[t];
  }
  return v;
}

}  // namespace digihead
