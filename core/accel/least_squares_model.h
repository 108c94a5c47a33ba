#pragma once

#include <span>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace digihead {

/// Least squares over the accelerometer features (thesis 4.4, reading note 7):
/// y ≈ w·z + bias, z the features standardised to zero mean and unit spread
/// (so the ridge term treats them alike and the cubes do not swamp the
/// conditioning). Figure 19 is rank-deficient on purpose — "(back 45, length 45)
/// /5" is a multiple of "back 45, length 45", several differences of means are
/// combinations of others — so the solve is a complete orthogonal
/// decomposition, which gives the minimum-norm solution instead of blowing up;
/// ridge > 0 adds λ·|w|² (the bias is not penalised).
class LeastSquaresModel {
 public:
  struct Options {
    double ridge = 0;  ///< λ ≥ 0, in units of the standardised features (per sample)
  };

  /// @param x rows = samples, columns = features; y = targets (one per row)
  /// @throws std::invalid_argument for no rows, mismatched sizes or ridge < 0
  static LeastSquaresModel fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, Options o);

  double predict(std::span<const double> row) const;
  Eigen::VectorXd predict(const Eigen::MatrixXd& x) const;
  Eigen::Index featureCount() const { return m_weights.size(); }

  nlohmann::json toJson() const;
  /// @throws std::invalid_argument if the arrays are missing or not `features` long
  static LeastSquaresModel fromJson(const nlohmann::json& j, std::size_t features);

 private:
  Eigen::VectorXd m_mean, m_scale, m_weights;
  double m_bias = 0;
  double m_ridge = 0;
};

}  // namespace digihead
