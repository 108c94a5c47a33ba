#include "accel/accel_drive_methods.h"

#include <algorithm>
#include <stdexcept>

#include "movement/movement_evaluation.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/drive_movement_detection.h"

namespace digihead {

std::vector<std::string> accelMethodNames() { return {"accel-lsq", "accel-tree", "accel-lsq-train", "accel-tree-train", "fused"}; }

std::vector<std::string> detectionMethodNames() {
  std::vector<std::string> names = visualMethodNames();
  for (const char* m : {"accel-lsq", "accel-tree", "fused"}) names.push_back(m);
  return names;
}

bool isAccelMethod(const std::string& method) {
  const auto n = accelMethodNames();
  return std::find(n.begin(), n.end(), method) != n.end();
}

namespace {

std::vector<MovementEstimate> accelEstimates(const Drive& drive, AccelLearner learner, bool trainingFigure,
                                             std::vector<int> frames, const AccelMethodOptions& o) {
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  const cv::Size size = drive.frameSize();
  if (o.model) {
    if (o.model->options().learner != learner)
      throw std::invalid_argument("the model is a '" + accelLearnerName(o.model->options().learner) +
                                  "' model, not a '" + accelLearnerName(learner) + "' one");
    if (trainingFigure) throw std::invalid_argument("the -train methods train on the drive itself; drop --model");
    const AccelFeatureStream stream = openAccelFeatureStream(drive, o.model->options().features);
    return o.model->estimate(stream, frames, size.width);
  }
  AccelTrainingOptions t;
  t.learner = learner;
  t.features = o.features;
  const AccelFeatureStream stream = openAccelFeatureStream(drive, t.features);
  const AccelSampleSet set = buildAccelSamples(drive.name(), size.width, stream, loadGoldMovement(drive, o.gold, size));
  const AccelValidation v = validateAccel(set, t, o.cv);
  // Gold frames: their validation estimate; others: the all-rows model.
  std::vector<MovementEstimate> out = AccelModel::train({set}, t).estimate(stream, frames, size.width);
  const auto& chosen = trainingFigure ? v.training : v.crossValidated;
  for (auto& e : out) {
    const auto it = std::lower_bound(set.frames.begin(), set.frames.end(), e.frame);
    if (it != set.frames.end() && *it == e.frame) e = chosen[static_cast<std::size_t>(it - set.frames.begin())];
  }
  return out;
}

// √(π/2)·MAE: the standard deviation of a Gaussian error with that mean
// absolute value, from a figure every model and validation already has.
constexpr double kSigmaPerMae = 1.2533141373155003;

// The cross-validated error of a saved model's learner, from its file's
// training record (rows-weighted over its drives); 0 if it has none.
double modelErrorSigma(const AccelModel& m) {
  const nlohmann::json& p = m.provenance();
  if (!p.contains("per_drive") || !p["per_drive"].is_array()) return 0;
  double sum = 0, rows = 0;
  for (const auto& d : p["per_drive"]) {
    const auto cv = d.find("cross_validated");
    if (cv == d.end() || !cv->contains("mae_px") || !(*cv)["mae_px"].is_number() || !d.contains("rows")) continue;
    const double n = d["rows"].get<double>();
    sum += n * (*cv)["mae_px"].get<double>();
    rows += n;
  }
  return rows > 0 ? kSigmaPerMae * sum / rows : 0;
}

}  // namespace

DriveFusion fuseDrive(const Drive& drive, const std::vector<int>& frames, const AccelMethodOptions& o, const JobControl& job) {
  DriveFusion d;
  CalibratedMethodOptions visual;
  visual.calibration = o.visualCalibration;
  visual.detection = o.visual;
  d.visual = visualMethodEstimates(drive, o.visualMethod, frames, visual, job);
  std::vector<int> sorted;
  for (const auto& e : d.visual) sorted.push_back(e.frame);
  FusionOptions fusion = o.fusion;
  if (o.model) {
    d.learner = o.model->options().learner;
    d.accel = accelEstimates(drive, d.learner, false, sorted, o);
    fusion.accelSigmaPx = modelErrorSigma(*o.model);
  } else {
    // Training on the drive's own gold frames: which learner suits depends on
    // how many there are (least squares with a hundred hand dots, the tree
    // with thousands of truth frames), so both are cross-validated and the
    // one with the lower cross-validated error on those frames is fused.
    const cv::Size size = drive.frameSize();
    const std::vector<GoldMovement> gold = loadGoldMovement(drive, o.gold, size);
    std::vector<MovementEstimate> lsq = accelEstimates(drive, AccelLearner::LeastSquares, false, sorted, o);
    std::vector<MovementEstimate> tree = accelEstimates(drive, AccelLearner::DecisionTree, false, sorted, o);
    const MovementScore lsqScore = scoreMovement(gold, lsq, size.width), treeScore = scoreMovement(gold, tree, size.width);
    d.learner = lsqScore.errorAdjacent < treeScore.errorAdjacent ? AccelLearner::LeastSquares : AccelLearner::DecisionTree;
    d.accel = d.learner == AccelLearner::LeastSquares ? std::move(lsq) : std::move(tree);
    // The gold frames' estimates are cross-validated, so their error is an honest σ.
    fusion.accelSigmaPx = kSigmaPerMae * (d.learner == AccelLearner::LeastSquares ? lsqScore.maePx : treeScore.maePx);
  }
  d.accelSigmaPx = fusion.accelSigmaPx;
  d.fusion = fuseMovement(d.visual, d.accel, fusion);
  return d;
}

std::vector<MovementEstimate> accelMethodEstimates(const Drive& drive, const std::string& method,
                                                   const std::vector<int>& frames, const AccelMethodOptions& o,
                                                   const JobControl& job) {
  if (method == "accel-lsq") return accelEstimates(drive, AccelLearner::LeastSquares, false, frames, o);
  if (method == "accel-tree") return accelEstimates(drive, AccelLearner::DecisionTree, false, frames, o);
  if (method == "accel-lsq-train") return accelEstimates(drive, AccelLearner::LeastSquares, true, frames, o);
  if (method == "accel-tree-train") return accelEstimates(drive, AccelLearner::DecisionTree, true, frames, o);
  if (method == "fused") return fuseDrive(drive, frames, o, job).fusion.fused;
  throw std::invalid_argument("unknown accelerometer method '" + method + "'");
}

std::vector<MovementEstimate> accelMethodEstimates(const Drive& drive, const std::string& method, const FrameRange& range,
                                                   const AccelMethodOptions& o, const JobControl& job) {
  return accelMethodEstimates(drive, method, drive.openFrames()->presentFrames(range), o, job);
}

AccelMethodOptions accelMethodOptions(const std::string& modelPath, GoldMovementSource gold) {
  AccelMethodOptions o;
  if (!modelPath.empty()) o.model = AccelModel::load(modelPath);
  o.gold = gold;
  return o;
}

}  // namespace digihead
