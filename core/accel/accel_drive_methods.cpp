#include "accel/accel_drive_methods.h"

#include <algorithm>
#include <stdexcept>

#include "eval/movement_evaluation.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/drive_movement_detection.h"

namespace digihead {

std::vector<std::string> accelMethodNames() { return {"accel-lsq", "accel-tree", "accel-lsq-train", "accel-tree-train", "fused"}; }

bool isAccelMethod(const std::string& method) {
  const auto n = accelMethodNames();
  return std::find(n.begin(), n.end(), method) != n.end();
}

namespace {

std::vector<MovementEstimate> accelEstimates(const Drive& drive, AccelLearner learner, bool trainingFigure,
                                             std::vector<int> frames, const AccelMethodOptions& o) {
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  const cv::Size size = drive.openFrames()->frameSize();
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

}  // namespace

DriveFusion fuseDrive(const Drive& drive, const std::vector<int>& frames, const AccelMethodOptions& o, const JobControl& job) {
  DriveFusion d;
  if (isCalibratedMethod(o.visualMethod)) {
    CalibratedMethodOptions c;
    c.calibration = o.visualCalibration;
    c.detection = o.visual;
    d.visual = calibratedMethodEstimates(drive, o.visualMethod, frames, c, job);
  } else {
    d.visual = detectDriveMovement(drive, o.visualMethod, o.visual, frames, job);
  }
  std::vector<int> sorted;
  for (const auto& e : d.visual) sorted.push_back(e.frame);
  if (o.model) {
    d.learner = o.model->options().learner;
    d.accel = accelEstimates(drive, d.learner, false, sorted, o);
  } else {
    // Training on the drive's own gold frames: which learner suits depends on
    // how many there are (least squares with a hundred hand dots, the tree
    // with thousands of truth frames), so both are cross-validated and the
    // one with the lower cross-validated error on those frames is fused.
    const cv::Size size = drive.openFrames()->frameSize();
    const std::vector<GoldMovement> gold = loadGoldMovement(drive, o.gold, size);
    std::vector<MovementEstimate> lsq = accelEstimates(drive, AccelLearner::LeastSquares, false, sorted, o);
    std::vector<MovementEstimate> tree = accelEstimates(drive, AccelLearner::DecisionTree, false, sorted, o);
    const double lsqError = scoreMovement(gold, lsq, size.width).errorAdjacent;
    const double treeError = scoreMovement(gold, tree, size.width).errorAdjacent;
    d.learner = lsqError < treeError ? AccelLearner::LeastSquares : AccelLearner::DecisionTree;
    d.accel = d.learner == AccelLearner::LeastSquares ? std::move(lsq) : std::move(tree);
  }
  d.fusion = fuseMovement(d.visual, d.accel, o.fusion);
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
  std::vector<int> frames;
  for (int f : drive.openFrames()->presentFrames())
    if ((!range.first || f >= *range.first) && (!range.last || f <= *range.last)) frames.push_back(f);
  return accelMethodEstimates(drive, method, frames, o, job);
}

AccelMethodOptions accelMethodOptions(const std::string& modelPath, const std::string& gold) {
  AccelMethodOptions o;
  if (!modelPath.empty()) o.model = AccelModel::load(modelPath);
  o.gold = gold;
  return o;
}

}  // namespace digihead
