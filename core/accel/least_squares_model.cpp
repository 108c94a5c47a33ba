#include "accel/least_squares_model.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace digihead {

LeastSquaresModel LeastSquaresModel::fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, Options o) {
  if (x.rows() == 0) throw std::invalid_argument("least squares: no training samples");
  if (x.rows() != y.size()) throw std::invalid_argument("least squares: features and targets differ in length");
  if (!(o.ridge >= 0)) throw std::invalid_argument("least squares: ridge must be >= 0");
  LeastSquaresModel m;
  m.m_ridge = o.ridge;
  const Eigen::Index n = x.rows(), p = x.cols();
  m.m_mean = x.colwise().mean().transpose();
  m.m_scale.resize(p);
  for (Eigen::Index c = 0; c < p; ++c) {
    const double sd = std::sqrt((x.col(c).array() - m.m_mean(c)).square().sum() / static_cast<double>(n));
    m.m_scale(c) = sd > 0 ? sd : 1.0;  // a constant column has no weight to give; keep it finite
  }
  Eigen::MatrixXd z = (x.rowwise() - m.m_mean.transpose()).array().rowwise() / m.m_scale.transpose().array();
  const double yMean = y.mean();
  const Eigen::VectorXd yc = y.array() - yMean;
  // Centred data: the bias is the target mean, and never penalised.
  if (o.ridge > 0) {
    Eigen::MatrixXd a(n + p, p);
    a << z, Eigen::MatrixXd::Identity(p, p) * std::sqrt(o.ridge * static_cast<double>(n));
    Eigen::VectorXd b(n + p);
    b << yc, Eigen::VectorXd::Zero(p);
    m.m_weights = a.completeOrthogonalDecomposition().solve(b);
  } else {
    m.m_weights = z.completeOrthogonalDecomposition().solve(yc);
  }
  m.m_bias = yMean;
  return m;
}

double LeastSquaresModel::predict(std::span<const double> row) const {
  double s = m_bias;
  for (Eigen::Index c = 0; c < m_weights.size(); ++c)
    s += m_weights(c) * (row[static_cast<std::size_t>(c)] - m_mean(c)) / m_scale(c);
  return s;
}

Eigen::VectorXd LeastSquaresModel::predict(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd z = (x.rowwise() - m_mean.transpose()).array().rowwise() / m_scale.transpose().array();
  return (z * m_weights).array() + m_bias;
}

nlohmann::json LeastSquaresModel::toJson() const {
  const auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  return {{"ridge", m_ridge}, {"bias", m_bias}, {"mean", vec(m_mean)}, {"scale", vec(m_scale)}, {"weights", vec(m_weights)}};
}

LeastSquaresModel LeastSquaresModel::fromJson(const nlohmann::json& j, std::size_t features) {
  LeastSquaresModel m;
  const auto vec = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != features)
      throw std::invalid_argument(std::string("least squares: '") + key + "' must be an array of " +
                                  std::to_string(features) + " numbers");
    const std::vector<double> v = j[key].get<std::vector<double>>();
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  m.m_mean = vec("mean");
  m.m_scale = vec("scale");
  m.m_weights = vec("weights");
  if (!j.contains("bias") || !j["bias"].is_number()) throw std::invalid_argument("least squares: 'bias' missing");
  m.m_bias = j["bias"].get<double>();
  m.m_ridge = j.value("ridge", 0.0);
  for (Eigen::Index c = 0; c < m.m_scale.size(); ++c)
    if (!(m.m_scale(c) > 0)) throw std::invalid_argument("least squares: 'scale' values must be positive");
  return m;
}

}  // namespace digihead
