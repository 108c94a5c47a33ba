#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"
#include "drive/camera_geometry.h"
#include "eval/cell_count_runs.h"
#include "eval/region_evaluation.h"
#include "movement/movement_classifier.h"
#include "pgrid/frame_classes.h"
#include "eval/grid_training.h"
#include "pgrid/pgrid_set.h"
#include "pgrid/probability_grid.h"

namespace digihead {

/// A drive whose hand-annotated frames build grids.
using SweepTrainDrive = GridTrainingDrive;

/// A drive whose hand-annotated frames are scored.
struct SweepTestDrive {
  std::filesystem::path drive;
  std::filesystem::path framesFrom;  ///< the frames scored are those with a mask here (DRIVE/annotations)
  std::filesystem::path gold;        ///< gold masks (DRIVE/annotations, or DRIVE/truth)
  FrameShifts classShifts;           ///< the class applied to a test frame (detector, or gold dots)
  FrameShifts fallbackShifts;
};

struct SweepOptions {
  int cell = 5;
  RegionOfInterest roi;
  GridWeights weights;
  MovementClassifier::Options classes;
  std::vector<double> thresholds;  ///< fixed thresholds for the Figure 44/46 tables
  std::vector<double> subsamples;
  int repeats = 5;
  std::uint64_t seed = 1;
  std::vector<GridMode> modes{GridMode::Thesis};
  std::vector<double> completenessLevels{0.4, 0.5, 0.6, 0.7, 0.8};
  /// Shrink mode: the k tried by cross-validation (prior worth k frames).
  std::vector<std::uint32_t> shrinkCandidates{0, 1, 2, 4, 8, 16, 32, 64, 128, 256, 1024};
};

/// Cell-level counts of every frame, computed once (the slow part: reading
/// masks), so that any (mode, sub-sample, threshold) point is a few sums.
/// Stored run-length encoded (CellCountRuns): memory grows by ≈ 2–5 kB a
/// frame, not the 24–48 kB of plain counts.
class SweepData {
 public:
  /// Reads all masks (in parallel). @throws InputError for a bad mask or size
  static SweepData load(const std::vector<SweepTrainDrive>& train, const std::vector<SweepTestDrive>& test,
                        const SweepOptions& options, const JobControl& job = {});

  struct TrainFrame {
    int drive = 0;
    int frame = 0;
    MovementClass cls = 0;
    CellCountRuns counts;     ///< whole-cell safe and unsafe counts of the ROI cells
    CellCountRuns roiCounts;  ///< same, clipped to the ROI (for cross-validation; shares `counts` when equal)
  };
  struct TestFrame {
    int drive = 0;
    int frame = 0;
    MovementClass cls = 0;
    int trainIndex = -1;  ///< the same frame in the training set, or −1
    CellCountRuns gold;  ///< gold safe and unsafe pixels per ROI cell (clipped to the ROI)
  };

  /// Where one drive's camera was found, for the report of a sweep across cameras.
  struct DriveCamera {
    std::filesystem::path drive;
    bool isTrain = false;
    CameraGeometry geometry;
    bool aligned = false;  ///< a test drive scored through FrameAlignment to the reference
  };
  /// The training drives' camera is the reference; a test drive of another
  /// frame size (or with a horizon in a drive.json) is scored in it: its gold
  /// masks (and, for the classifier, its frames) are mapped into the
  /// reference geometry by testAlignment(), exactly as annotate maps them,
  /// and its pixels outside the reference frame are not scored. Empty when
  /// every drive has the reference's frame size and none gives a horizon
  /// (one camera: nothing estimated).
  const std::vector<DriveCamera>& cameras() const { return m_cameras; }
  /// The reference geometry (the training drives'; the first drive's frame centre when one camera).
  const CameraGeometry& referenceCamera() const { return m_reference; }
  /// Maps test drive `drive`'s pixels into the reference geometry (identity when one camera).
  const FrameAlignment& testAlignment(int drive) const { return m_alignment.at(static_cast<std::size_t>(drive)); }
  /// cameras() as JSON: [{"drive", "role", "width", "height", "horizon_row", "centre_column", "horizon_from", "aligned"}].
  nlohmann::json camerasJson() const;
  /// cameras() as text lines ("" when empty).
  std::string camerasText() const;

  const std::vector<TrainFrame>& trainFrames() const { return m_train; }
  const std::vector<TestFrame>& testFrames() const { return m_test; }
  cv::Size frameSize() const { return m_size; }
  /// Cells of the layout that meet the ROI: columns [c0, c1) × rows [r0, r1).
  int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
  int roiCells() const { return (c1 - c0) * (r1 - r0); }
  /// Whole-cell pixel count and ROI pixel count of ROI cell i.
  std::vector<std::uint32_t> cellArea, roiArea;
  std::size_t trainWithoutClass = 0, testWithoutClass = 0;
  bool overlap() const;

 private:
  cv::Size m_size;
  CameraGeometry m_reference;
  std::vector<FrameAlignment> m_alignment;  // per test drive
  std::vector<DriveCamera> m_cameras;
  std::vector<TrainFrame> m_train;
  std::vector<TestFrame> m_test;
};

/// Accuracy and completeness of one evaluation (pixel tallies over ROI cells).
struct SweepTally {
  double gold = 0, classified = 0, correct = 0, silent = 0, silentAnnotated = 0;
  double completeness() const;
  double accuracy() const;
};

/// One point of the accuracy–completeness curve (decreasing threshold).
struct CurvePoint {
  double threshold = 0;  ///< the cells with confidence max(v, 1 − v) ≥ this are classified
  double classified = 0, correct = 0;
};

/// The whole accuracy–completeness curve of a set of class grids on a set of
/// test aggregates, exactly: a cell is classified iff max(v, 1 − v) ≥ T and
/// then its label is safe iff v ≥ 0.5, independent of T (rule of ThresholdRule).
struct AccuracyCurve {
  double gold = 0;
  std::vector<CurvePoint> points;  ///< completeness ascending
  /// Accuracy at a completeness (fraction): the correct count is interpolated
  /// linearly in the classified count between neighbouring curve points; NaN
  /// if the curve never reaches that completeness.
  double accuracyAt(double completeness) const;
};

/// Grids of one draw and the evaluation machinery (exposed for tests and benchmarks).
class SweepEvaluator {
 public:
  explicit SweepEvaluator(const SweepData& data, const SweepOptions& options);

  /// Per-class sums of the chosen training frames (indices into trainFrames()).
  struct ClassSums {
    std::vector<std::vector<CellCounts>> byClass;  ///< by classifier index, ROI cells
    std::vector<std::uint32_t> frames;             ///< by classifier index
  };
  ClassSums sumTraining(const std::vector<std::size_t>& frames, bool clippedToRoi = false) const;
  /// The effective cells of every class under a mode (fallback included).
  std::vector<std::vector<CellCounts>> classGrids(const ClassSums& sums, GridMode mode, std::uint32_t shrinkFrames) const;

  /// Gold sums per test class (by classifier index) of the test frames, excluding training indices in `exclude` (sorted).
  struct GoldSums {
    std::vector<std::vector<std::uint64_t>> safe, unsafe;  ///< by class index, ROI cells
    std::vector<std::uint32_t> frames;
    std::size_t totalFrames = 0;
  };
  GoldSums sumGold(const std::vector<std::size_t>& excludeTrain) const;
  /// Gold sums of training frames themselves (cross-validation folds), classes as trained.
  GoldSums sumTrainingAsGold(const std::vector<std::size_t>& frames) const;

  SweepTally evaluate(const std::vector<std::vector<CellCounts>>& grids, const GoldSums& gold, const ThresholdRule& rule) const;
  AccuracyCurve curve(const std::vector<std::vector<CellCounts>>& grids, const GoldSums& gold) const;

  /// Chooses the shrinkage k by 2-fold cross-validation on the given training
  /// frames (each class split by alternation): the candidate with the best mean
  /// accuracy at the completeness levels (ties: smaller k).
  std::uint32_t chooseShrinkFrames(const std::vector<std::size_t>& frames) const;

  /// The training frames grouped by class (indices into trainFrames()).
  std::map<MovementClass, std::vector<std::size_t>> trainByClass() const;

 private:
  const SweepData& m_data;
  const SweepOptions& m_options;
  MovementClassifier m_classifier;
};

/// Mean and spread over repeats.
struct SweepStat {
  double mean = 0, std = 0;
  int n = 0;  ///< repeats that gave a number (n/a ones are left out)

  /// Mean and sample standard deviation (0 for one value) of `values`; NaN
  /// mean and std when there are none.
  static SweepStat of(const std::vector<double>& values);
};

struct SweepPoint {
  GridMode mode = GridMode::Thesis;
  /// An appearance annotator ("classifier", "combined") scored beside the
  /// grids, or empty: the point is grid mode `mode`'s.
  std::string annotator;
  std::string protocol;  ///< "thesis" (test on all annotated frames) or "honest" (only frames not used to build the grids)
  double subsample = 0;
  double threshold = 0;
  SweepStat accuracy, completeness, silentAnnotated;
  /// The name the outputs give it: the annotator, else the grid mode's name.
  std::string modeName() const;
};

struct EqualCompletenessPoint {
  GridMode mode = GridMode::Thesis;
  std::string annotator;  ///< as SweepPoint::annotator
  std::string protocol;
  double subsample = 0;
  double completeness = 0;
  SweepStat accuracy;
  std::string modeName() const;
};

struct SweepResult {
  std::vector<SweepPoint> points;
  std::vector<EqualCompletenessPoint> equalCompleteness;
  /// Shrink mode: the k chosen per (subsample, repeat).
  std::vector<std::pair<double, std::uint32_t>> shrinkChosen;
  std::size_t trainFrames = 0, testFrames = 0;
  bool overlap = false;
  double seconds = 0;

  /// The documented JSON (docs/pgrid.md, "sweep JSON").
  nlohmann::json toJson() const;
  /// One row per point: mode,protocol,subsample,threshold,accuracy,accuracy_std,completeness,completeness_std,silent_annotated.
  std::string toCsv() const;
  /// Figure 44/46-style tables and the equal-completeness table, as text.
  std::string toText() const;
};

/// Runs the full sweep. Honest points are n/a (std::nullopt → NaN mean, n = 0)
/// when a draw leaves no test frame out.
SweepResult runSweep(const SweepData& data, const SweepOptions& options, const JobControl& job = {});

/// Renders accuracy–completeness plots (one panel per mode × protocol, a curve per sub-sample) as a PNG-able image.
cv::Mat plotSweep(const SweepResult& result);

}  // namespace digihead
