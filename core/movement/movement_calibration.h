#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "movement/movement_evaluation.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// A visual detector's shift, recalibrated from hand movement dots (beyond
/// the thesis). `klt` splits its shift into what the camera's rotation
/// explains and the parallax of the centre's scene point
/// (MovementEstimate::rotationShiftX); both parts come out systematically
/// short in bends (docs/movement.md). The calibrated shift is
///   rotationGain · rotation + parallaxGain · (shift − rotation),
/// an estimate without a rotation part counting as all rotation. The two
/// gains are fitted to the dots an annotator clicks anyway (every 100th
/// frame, every 10th in turns), so this is learning by demonstration, like
/// the accelerometer methods; a calibration from one drive applies to
/// another seen from the same camera mount.
///
/// The fit: least squares of the dot's shift on the two parts, reweighted
/// robustly (Cauchy, `robustScalePx`, so a wrong detection does not pull the
/// gains), with a Gaussian prior that each gain is 1 ± `gainPriorSigma`
/// against dots `dotSigmaPx` apart from the truth. The prior keeps a drive
/// with few dots (or dots only on straight road, where the parts are ~0)
/// at the detector's own answer.
class MovementCalibration {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr const char* kFormatName = "digihead-movement-calibration";

  struct Options {
    double dotSigmaPx = 2.0;      ///< a hand dot's error: "about ±2 px" (issue 3; docs/synthetic_drives.md)
    double gainPriorSigma = 0.1;  ///< how far from 1 a gain is expected before seeing dots
    double robustScalePx = 3.0;   ///< Cauchy scale of the reweighting (blunders, wrong detections)
    int rounds = 10;              ///< reweighting rounds
  };

  /// Gains 1 and 1: the detector unchanged.
  MovementCalibration() = default;
  MovementCalibration(double rotationGain, double parallaxGain) : m_rotationGain(rotationGain), m_parallaxGain(parallaxGain) {}

  /// Fits the gains to the gold shifts of the frames that have both a gold
  /// shift and a valid estimate (matched by frame; `estimates` in any order).
  static MovementCalibration fit(const std::vector<GoldMovement>& gold, const std::vector<MovementEstimate>& estimates,
                                 const Options& options);
  static MovementCalibration fit(const std::vector<GoldMovement>& gold, const std::vector<MovementEstimate>& estimates) {
    return fit(gold, estimates, Options{});
  }

  double rotationGain() const { return m_rotationGain; }
  double parallaxGain() const { return m_parallaxGain; }
  std::size_t dots() const { return m_dots; }  ///< dots the fit used

  /// The estimate with its shift (and rotation part) recalibrated; an
  /// invalid estimate is returned as it is.
  MovementEstimate apply(const MovementEstimate& e) const;
  std::vector<MovementEstimate> apply(const std::vector<MovementEstimate>& estimates) const;

  /// Which detector and drives it was fitted on (for the file).
  const nlohmann::json& provenance() const { return m_provenance; }
  void setProvenance(nlohmann::json p) { m_provenance = std::move(p); }

  /// The calibration file (docs/formats.md, "Movement calibration"): JSON, written atomically.
  /// @throws OutputError if it cannot be written
  void save(const std::filesystem::path& path) const;
  /// @throws InputError naming the file and key for bad JSON, a wrong format
  ///         name, a newer version or a gain that is not a finite number
  static MovementCalibration load(const std::filesystem::path& path);
  nlohmann::json toJson() const;
  static MovementCalibration fromJson(const nlohmann::json& j, const std::string& name);

 private:
  double m_rotationGain = 1, m_parallaxGain = 1;
  std::size_t m_dots = 0;
  nlohmann::json m_provenance = nlohmann::json::object();
};

}  // namespace digihead
