#include "appearance/appearance_calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace digihead {

namespace {

double logit(double p) {
  const double q = std::clamp(p, AppearanceCalibration::kEpsilon, 1 - AppearanceCalibration::kEpsilon);
  return std::log(q / (1 - q));
}
double sigmoid(double z) { return 1 / (1 + std::exp(-z)); }

}  // namespace

float AppearanceCalibration::applyClassifier(float c) const {
  if (!fitted) return c;
  return static_cast<float>(sigmoid(classifier[0] * logit(c) + classifier[1]));
}

float AppearanceCalibration::applyCombined(float c, float g) const {
  if (!std::isfinite(g)) return applyClassifier(c);
  if (!fitted) return 0.5f * (c + g);
  return static_cast<float>(sigmoid(combined[0] * logit(c) + combined[1] * logit(g) + combined[2]));
}

std::vector<double> fitLogistic(const std::vector<std::vector<double>>& x, const std::vector<int>& y,
                                const std::vector<double>& w, double ridge) {
  if (x.empty() || x.size() != y.size() || x.size() != w.size()) throw std::invalid_argument("logistic fit: mismatched inputs");
  const int d = static_cast<int>(x.front().size()) + 1;
  if (d > 4) throw std::invalid_argument("logistic fit: at most three inputs");
  // Small fixed-capacity vectors: no allocation per point and step.
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  bool seen[2] = {false, false};
  for (int l : y) seen[l ? 1 : 0] = true;
  if (!seen[0] || !seen[1]) throw std::invalid_argument("logistic fit: needs both labels");
  double total = 0;
  for (double wi : w) total += wi;
  const double lambda = ridge * total;  // ridge on the slopes, scaled to the data's weight
  const auto input = [&](std::size_t i) {
    Vec xi(d);
    for (int k = 0; k + 1 < d; ++k) xi(k) = x[i][static_cast<std::size_t>(k)];
    xi(d - 1) = 1;
    return xi;
  };
  // Penalised log-likelihood, for the step control.
  const auto objective = [&](const Vec& b) {
    double ll = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double z = input(i).dot(b);
      // log σ(z) = −log(1 + e^−z), written to stay finite for large |z|
      const double logP = z >= 0 ? -std::log1p(std::exp(-z)) : z - std::log1p(std::exp(z));
      const double log1mP = z >= 0 ? -z - std::log1p(std::exp(-z)) : -std::log1p(std::exp(z));
      ll += w[i] * (y[i] ? logP : log1mP);
    }
    for (int k = 0; k + 1 < d; ++k) ll -= 0.5 * lambda * b(k) * b(k);
    return ll;
  };
  // Newton from zero (every P = 0.5) with step halving, so a badly scaled
  // start cannot diverge.
  Vec beta = Vec::Zero(d);
  double current = objective(beta);
  for (int step = 0; step < 50; ++step) {
    Mat h = Mat::Zero(d, d);
    Vec g = Vec::Zero(d);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vec xi = input(i);
      const double p = sigmoid(xi.dot(beta));
      g += w[i] * (y[i] - p) * xi;
      h += w[i] * p * (1 - p) * xi * xi.transpose();
    }
    for (int k = 0; k + 1 < d; ++k) {
      g(k) -= lambda * beta(k);
      h(k, k) += lambda;
    }
    Vec delta = h.ldlt().solve(g);
    double next = objective(beta + delta);
    for (int halving = 0; halving < 30 && !(next >= current); ++halving) {
      delta *= 0.5;
      next = objective(beta + delta);
    }
    if (!(next >= current)) break;
    beta += delta;
    const bool done = current - next > -1e-12 * std::abs(current) && delta.cwiseAbs().maxCoeff() < 1e-9;
    current = next;
    if (done || delta.cwiseAbs().maxCoeff() < 1e-10) break;
  }
  return std::vector<double>(beta.data(), beta.data() + d);
}

AppearanceCalibration fitCalibration(const std::vector<CalibrationPoint>& points, int folds) {
  std::vector<std::vector<double>> xc, xs;
  std::vector<int> y;
  std::vector<double> w;
  for (const CalibrationPoint& p : points) {
    xc.push_back({logit(p.score)});
    xs.push_back({logit(p.score), logit(p.grid)});
    y.push_back(p.label);
    w.push_back(p.weight);
  }
  const std::vector<double> a = fitLogistic(xc, y, w), b = fitLogistic(xs, y, w);
  AppearanceCalibration c;
  c.fitted = true;
  c.classifier = {a[0], a[1]};
  c.combined = {b[0], b[1], b[2]};
  c.samples = points.size();
  c.folds = folds;
  return c;
}

}  // namespace digihead
