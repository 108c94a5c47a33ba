#include "movement/movement_calibration.h"

#include <cmath>
#include <fstream>
#include <unordered_map>

#include "common/error.h"
#include "drive/json_file.h"
#include "drive/atomic_file.h"

namespace digihead {

namespace {

// The two parts of an estimate's shift: (rotation, parallax).
std::pair<double, double> partsOf(const MovementEstimate& e) {
  const double rotation = std::isfinite(e.rotationShiftX) ? e.rotationShiftX : e.shiftX;
  return {rotation, e.shiftX - rotation};
}

}  // namespace

MovementCalibration MovementCalibration::fit(const std::vector<GoldMovement>& gold,
                                             const std::vector<MovementEstimate>& estimates, const Options& o) {
  std::unordered_map<int, const MovementEstimate*> byFrame;
  for (const auto& e : estimates)
    if (e.valid()) byFrame[e.frame] = &e;
  struct Row { double r, p, y; };
  std::vector<Row> rows;
  for (const auto& g : gold)
    if (const auto it = byFrame.find(g.frame); it != byFrame.end() && std::isfinite(g.shiftX)) {
      const auto [r, p] = partsOf(*it->second);
      rows.push_back({r, p, g.shiftX});
    }
  // The prior as two extra observations: (g − 1)/σ_g against residuals /σ_dot,
  // i.e. a ridge of λ = (σ_dot/σ_g)² towards 1.
  const double lambda = (o.dotSigmaPx / o.gainPriorSigma) * (o.dotSigmaPx / o.gainPriorSigma);
  double gr = 1, gp = 1;
  for (int round = 0; round < std::max(1, o.rounds); ++round) {
    double a = lambda, b = 0, c = lambda, u = lambda, v = lambda;  // [a b; b c]·[gr gp] = [u v]
    for (const Row& row : rows) {
      const double res = (row.y - gr * row.r - gp * row.p) / o.robustScalePx;
      const double w = round == 0 ? 1.0 : 1.0 / (1.0 + res * res);
      a += w * row.r * row.r;
      b += w * row.r * row.p;
      c += w * row.p * row.p;
      u += w * row.r * row.y;
      v += w * row.p * row.y;
    }
    const double det = a * c - b * b;  // ≥ λ² > 0
    gr = (u * c - b * v) / det;
    gp = (a * v - b * u) / det;
  }
  MovementCalibration m(gr, gp);
  m.m_dots = rows.size();
  return m;
}

MovementEstimate MovementCalibration::apply(const MovementEstimate& e) const {
  if (!e.valid()) return e;
  MovementEstimate out = e;
  const auto [r, p] = partsOf(e);
  out.rotationShiftX = m_rotationGain * r;
  out.shiftX = out.rotationShiftX + m_parallaxGain * p;
  return out;
}

std::vector<MovementEstimate> MovementCalibration::apply(const std::vector<MovementEstimate>& estimates) const {
  std::vector<MovementEstimate> out;
  out.reserve(estimates.size());
  for (const auto& e : estimates) out.push_back(apply(e));
  return out;
}

nlohmann::json MovementCalibration::toJson() const {
  return {{"format", kFormatName},
          {"version", kFormatVersion},
          {"rotation_gain", m_rotationGain},
          {"parallax_gain", m_parallaxGain},
          {"dots", m_dots},
          {"provenance", m_provenance}};
}

MovementCalibration MovementCalibration::fromJson(const nlohmann::json& j, const std::string& name) {
  const auto fail = [&](const std::string& key, const std::string& what) { return InputError(name, "key '" + key + "'", what); };
  requireFormatAndVersion(j, name, kFormatName, kFormatVersion, "a movement calibration");
  const auto gain = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw fail(key, "missing or not a number");
    const double g = j[key].get<double>();
    if (!std::isfinite(g)) throw fail(key, "not a finite number");
    return g;
  };
  MovementCalibration m(gain("rotation_gain"), gain("parallax_gain"));
  if (j.contains("dots")) {
    if (!j["dots"].is_number_unsigned()) throw fail("dots", "not a count");
    m.m_dots = j["dots"].get<std::size_t>();
  }
  if (j.contains("provenance")) m.m_provenance = j["provenance"];
  return m;
}

void MovementCalibration::save(const std::filesystem::path& path) const {
  writeFileAtomically(path, toJson().dump(1) + "\n");
}

MovementCalibration MovementCalibration::load(const std::filesystem::path& path) {
  return fromJson(readJsonFile(path, "movement calibration"), path.string());
}

}  // namespace digihead
