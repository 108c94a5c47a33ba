#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/types.hpp>

#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "movement/movement_classifier.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// The gold movement of one frame: shift = dot_x − centre_x in full-resolution
/// pixels of frame t (the sign convention of MovementEstimate).
struct GoldMovement {
  int frame = 0;
  double shiftX = 0;
};

/// Gold shifts from movement dots (annotations/ or truth/movement.csv) of
/// frames `frameSize` px large, ascending by frame.
std::vector<GoldMovement> goldFromDots(const MovementDots& dots, cv::Size frameSize);

/// One method's estimates on one drive, compared with the gold standard
/// (thesis 4.7). Every gold frame is tested; a frame without an estimate (no
/// entry, or not valid()) counts as a miss for both error rates and is left
/// out of the pixel error.
struct MovementScore {
  std::string drive;
  std::string method;
  std::string style;        ///< "city", "mountain", … or "" (see driveStyle())
  int frames = 0;           ///< gold frames tested
  int missesAdjacent = 0;   ///< estimated class not equal or next to the gold class
  int missesExact = 0;      ///< estimated class not the gold class
  int noEstimate = 0;       ///< gold frames without a valid estimate
  double errorAdjacent = 0; ///< missesAdjacent / frames (the thesis's error rate)
  double errorExact = 0;    ///< missesExact / frames
  double maePx = 0;         ///< mean |estimated − gold shift| over frames with an estimate (px)
  /// confusion[g][e]: gold class index g, estimated class index e
  /// (MovementClassifier::index); the last column counts no-estimate frames.
  std::vector<std::vector<int>> confusion;
  /// How well the estimates' confidence ranks them by their error (frames
  /// with an estimate; NaN where undefined, e.g. no error to rank).
  struct ConfidenceRanking {
    /// Share of the absolute pixel error in the least confident 5 % and 10 %
    /// of the frames (⌈n·p⌉ frames, ties broken by frame number).
    double errorShareLeast5 = 0, errorShareLeast10 = 0;
    /// ROC AUC of (1 − confidence) as a detector of adjacency / exact-class
    /// errors: the chance that an erring frame is less confident than a right
    /// one (ties count half).
    double aucAdjacent = 0, aucExact = 0;
  } confidence;

  nlohmann::json toJson(const MovementClassifier& classifier) const;
};

/// One scored frame, for rankByConfidence().
struct ConfidenceSample {
  int frame = 0;
  double confidence = 0;
  double absErrorPx = 0;
  bool adjacentMiss = false, exactMiss = false;
};
/// The figures of MovementScore::confidence from the scored frames.
MovementScore::ConfidenceRanking rankByConfidence(std::vector<ConfidenceSample> samples);

/// Scores `estimates` (any order; matched to gold by frame) against `gold`.
/// @param frameWidth full-resolution frame width, for the class bands
MovementScore scoreMovement(const std::vector<GoldMovement>& gold, const std::vector<MovementEstimate>& estimates,
                            int frameWidth, const MovementClassifier& classifier = MovementClassifier{});

/// Estimates of several methods on one drive: the evaluation does not care
/// where they come from (visual detectors, accelerometer learners, fusion),
/// so new methods join the table by adding their vectors here.
struct DriveMethodEstimates {
  std::string drive;
  std::string style;
  int frameWidth = 0;
  std::vector<GoldMovement> gold;
  std::map<std::string, std::vector<MovementEstimate>> byMethod;
};

/// Where a drive's gold movement dots are read from: the hand-placed dots of
/// annotations/, the exact ones of truth/ (synthetic drives), or the hand dots
/// where the drive has any, else the truth.
enum class GoldMovementSource { Hand, Truth, HandElseTruth };

/// "annotations", "truth", "auto" — the names the CLI and provenance use.
const std::vector<std::string>& goldMovementSourceNames();
std::string goldMovementSourceName(GoldMovementSource source);
/// @throws std::invalid_argument naming the accepted names
GoldMovementSource parseGoldMovementSource(const std::string& name);

/// Loads the gold movement of a drive from `source`.
/// @throws InputError if the folder it names has no movement.csv
std::vector<GoldMovement> loadGoldMovement(const Drive& drive, GoldMovementSource source, cv::Size frameSize);

/// A drive's name, style, width and gold frames, read from its movement dots.
/// @throws InputError naming the file when the drive has no such gold standard
DriveMethodEstimates driveMovementGold(const Drive& drive, GoldMovementSource source);

/// Figure 29 / Figure 31: per drive × method scores, then per method the
/// Max / Min / Mean / sample standard deviation over drives of each rate,
/// overall and per style.
struct MovementEvaluation {
  std::vector<std::string> methods;  ///< column order
  std::vector<MovementScore> results;  ///< drive-major, methods in column order
  struct Stats {
    double max = 0, min = 0, mean = 0, stddev = 0;  ///< stddev: sample (n − 1), 0 for one drive
    int drives = 0;
  };
  /// Statistic of one rate for a set of drives, by method.
  using StatsByMethod = std::map<std::string, Stats>;
  StatsByMethod overallAdjacent, overallExact, overallMae;
  std::map<std::string, StatsByMethod> styleAdjacent, styleExact, styleMae;  ///< key: style

  /// The JSON of docs/movement.md: {"results": [...], "summary": {...}, "by_style": {...}}.
  nlohmann::json toJson(const MovementClassifier& classifier = MovementClassifier{}) const;
  /// The Figure 29 / 31 layout as plain text (rates in %).
  std::string toText() const;
};

MovementEvaluation evaluateMovement(const std::vector<DriveMethodEstimates>& drives, const std::vector<std::string>& methods,
                                    const MovementClassifier& classifier = MovementClassifier{});

/// Statistics of `values` (sample deviation; empty input gives zeros).
MovementEvaluation::Stats describe(const std::vector<double>& values);

/// The driving style of a drive from its drive.json extras: a top-level
/// "style" string, else "generator"."options"."style" (synthetic drives),
/// else "synth"."style"; "" if none.
std::string driveStyle(const nlohmann::json& driveExtra);

}  // namespace digihead
