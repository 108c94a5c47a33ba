#include "accel/decision_tree_model.h"

#include <stdexcept>

#include <opencv2/core/persistence.hpp>

namespace digihead {

namespace {

cv::Mat toFloatMat(const Eigen::MatrixXd& x) {
  cv::Mat m(static_cast<int>(x.rows()), static_cast<int>(x.cols()), CV_32F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<float>(r, c) = static_cast<float>(x(r, c));
  return m;
}

}  // namespace

DecisionTreeModel DecisionTreeModel::fit(const Eigen::MatrixXd& x, const std::vector<MovementClass>& classes, Options o) {
  if (x.rows() == 0) throw std::invalid_argument("decision tree: no training samples");
  if (static_cast<std::size_t>(x.rows()) != classes.size())
    throw std::invalid_argument("decision tree: features and classes differ in length");
  DecisionTreeModel m;
  m.m_o = o;
  m.m_featureCount = static_cast<int>(x.cols());
  m.m_tree = cv::ml::DTrees::create();
  m.m_tree->setMaxDepth(o.maxDepth);
  m.m_tree->setMinSampleCount(o.minSampleCount);
  m.m_tree->setCVFolds(0);
  m.m_tree->setUseSurrogates(false);
  m.m_tree->setUse1SERule(false);
  m.m_tree->setTruncatePrunedTree(false);
  m.m_tree->setMaxCategories(16);
  cv::Mat responses(static_cast<int>(classes.size()), 1, CV_32S);
  for (std::size_t i = 0; i < classes.size(); ++i) responses.at<int>(static_cast<int>(i)) = classes[i];
  // Every feature is ordered; the response is categorical (a classification tree).
  cv::Mat varType(m.m_featureCount + 1, 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  varType.at<uchar>(m.m_featureCount) = cv::ml::VAR_CATEGORICAL;
  const auto data = cv::ml::TrainData::create(toFloatMat(x), cv::ml::ROW_SAMPLE, responses, cv::noArray(), cv::noArray(),
                                              cv::noArray(), varType);
  if (!m.m_tree->train(data)) throw std::runtime_error("decision tree: OpenCV training failed");
  return m;
}

MovementClass DecisionTreeModel::predict(std::span<const double> row) const {
  if (row.size() < static_cast<std::size_t>(m_featureCount))
    throw std::invalid_argument("decision tree: a row of " + std::to_string(row.size()) + " features, the tree needs " +
                                std::to_string(m_featureCount));
  cv::Mat sample(1, m_featureCount, CV_32F);
  for (int c = 0; c < m_featureCount; ++c) sample.at<float>(c) = static_cast<float>(row[static_cast<std::size_t>(c)]);
  return static_cast<MovementClass>(std::lround(m_tree->predict(sample)));
}

std::string DecisionTreeModel::serialise() const {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "digihead_tree" << "{";
  fs << "feature_count" << m_featureCount << "max_depth" << m_o.maxDepth << "min_sample_count" << m_o.minSampleCount;
  fs << "tree" << "{";
  m_tree->write(fs);
  fs << "}" << "}";
  return fs.releaseAndGetString();
}

DecisionTreeModel DecisionTreeModel::deserialise(const std::string& text) {
  DecisionTreeModel m;
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    const cv::FileNode root = fs["digihead_tree"];
    if (root.empty()) throw std::invalid_argument("decision tree: no 'digihead_tree' node");
    m.m_featureCount = static_cast<int>(root["feature_count"]);
    m.m_o.maxDepth = static_cast<int>(root["max_depth"]);
    m.m_o.minSampleCount = static_cast<int>(root["min_sample_count"]);
    m.m_tree = cv::ml::DTrees::create();
    m.m_tree->read(root["tree"]);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(std::string("decision tree: cannot read the tree: ") + e.what());
  }
  if (m.m_featureCount < 1 || !m.m_tree->isTrained()) throw std::invalid_argument("decision tree: the tree is empty");
  return m;
}

}  // namespace digihead
