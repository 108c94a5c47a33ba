// The movement detectors against the two plain OpenCV pipelines a researcher
// would try first, on the same frames, scored by the same code
// (scoreMovement, as evaluate-movement scores):
//  - orb-ransac: ORB (1,000 features) between frame t−lag and frame t,
//    brute-force Hamming matching with cross-check, estimateAffinePartial2D
//    (RANSAC); shift = where the fit moves the image centre;
//  - chained-steps: for every pair of consecutive frames, 600 Shi–Tomasi
//    corners, pyramidal LK (21×21, 3 levels) both ways with a 0.5 px
//    forward–backward check, estimateAffinePartial2D (RANSAC, 1 px); the lag
//    steps composed; shift = where the composition moves the image centre.
// Both run on full-resolution greyscale frames. Also prints how well each
// method's confidence ranks its frames (the baselines have none: their
// confidence is the RANSAC inlier share).
//
//   digihead_movement_baselines DRIVE... [--gold truth|annotations|auto] [--methods klt,...] [--json]
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "common/error.h"
#include "common/image_geometry.h"
#include "drive/drive.h"
#include "movement/movement_evaluation.h"
#include "movement/calibrated_drive_movement.h"

using namespace digihead;

namespace {

cv::Matx33d homogeneous(const cv::Mat& a) {
  return {a.at<double>(0, 0), a.at<double>(0, 1), a.at<double>(0, 2), a.at<double>(1, 0), a.at<double>(1, 1),
          a.at<double>(1, 2), 0, 0, 1};
}

MovementEstimate centreShiftOf(const cv::Matx33d& m, cv::Size size, double inlierShare) {
  MovementEstimate e;
  const cv::Point2d c = imageCentre(size);
  const cv::Vec3d p = m * cv::Vec3d(c.x, c.y, 1);
  e.shiftX = p[0] - c.x;
  e.shiftY = p[1] - c.y;
  e.confidence = inlierShare;
  return e;
}

MovementEstimate orbRansac(const cv::Mat& a, const cv::Mat& b) {
  const auto orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb->detectAndCompute(a, cv::noArray(), ka, da);
  orb->detectAndCompute(b, cv::noArray(), kb, db);
  MovementEstimate none;
  none.flags = kNoEstimate;
  if (da.empty() || db.empty()) return none;
  cv::BFMatcher matcher(cv::NORM_HAMMING, true);
  std::vector<cv::DMatch> matches;
  matcher.match(da, db, matches);
  if (matches.size() < 3) return none;
  std::vector<cv::Point2f> pa, pb;
  for (const auto& m : matches) {
    pa.push_back(ka[static_cast<std::size_t>(m.queryIdx)].pt);
    pb.push_back(kb[static_cast<std::size_t>(m.trainIdx)].pt);
  }
  std::vector<unsigned char> inl;
  const cv::Mat fit = cv::estimateAffinePartial2D(pa, pb, inl, cv::RANSAC);
  if (fit.empty()) return none;
  return centreShiftOf(homogeneous(fit), a.size(), cv::countNonZero(inl) / static_cast<double>(inl.size()));
}

// One consecutive step of the chained baseline; none where it does not hold.
std::optional<std::pair<cv::Matx33d, double>> chainedStep(const cv::Mat& a, const cv::Mat& b) {
  std::vector<cv::Point2f> pa;
  cv::goodFeaturesToTrack(a, pa, 600, 0.01, 7);
  if (pa.size() < 3) return std::nullopt;
  std::vector<cv::Point2f> pb, back;
  std::vector<unsigned char> okF, okB;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(a, b, pa, pb, okF, err, cv::Size(21, 21), 3);
  cv::calcOpticalFlowPyrLK(b, a, pb, back, okB, err, cv::Size(21, 21), 3);
  std::vector<cv::Point2f> from, to;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (okF[i] && okB[i] && cv::norm(back[i] - pa[i]) <= 0.5) {
      from.push_back(pa[i]);
      to.push_back(pb[i]);
    }
  if (from.size() < 3) return std::nullopt;
  std::vector<unsigned char> inl;
  const cv::Mat fit = cv::estimateAffinePartial2D(from, to, inl, cv::RANSAC, 1.0);
  if (fit.empty()) return std::nullopt;
  return std::make_pair(homogeneous(fit), cv::countNonZero(inl) / static_cast<double>(inl.size()));
}

struct Baselines {
  std::vector<MovementEstimate> orb, chained;
};

Baselines runBaselines(const Drive& drive, const std::vector<int>& frames, int lag) {
  const auto source = drive.openFrames();
  std::map<int, cv::Mat> grey;  // decoded once, kept while needed
  auto frame = [&](int f) -> const cv::Mat& {
    auto it = grey.find(f);
    if (it == grey.end()) it = grey.emplace(f, source->read(f, FrameMode::Gray)).first;
    return it->second;
  };
  std::map<int, std::optional<std::pair<cv::Matx33d, double>>> steps;  // step f−1 → f
  Baselines out;
  for (const int t : frames) {
    MovementEstimate orb, chain;
    orb.flags = chain.flags = kNoEstimate;
    if (source->has(t) && source->has(t - lag)) {
      orb = orbRansac(frame(t - lag), frame(t));
      cv::Matx33d m = cv::Matx33d::eye();
      double share = 1;
      bool whole = true;
      for (int f = t - lag + 1; f <= t && whole; ++f) {
        if (!source->has(f) || !source->has(f - 1)) {
          whole = false;
          break;
        }
        auto it = steps.find(f);
        if (it == steps.end()) it = steps.emplace(f, chainedStep(frame(f - 1), frame(f))).first;
        if (!it->second) whole = false;
        else {
          m = it->second->first * m;
          share = std::min(share, it->second->second);
        }
      }
      if (whole) chain = centreShiftOf(m, frame(t).size(), share);
    }
    orb.frame = chain.frame = t;
    out.orb.push_back(orb);
    out.chained.push_back(chain);
    grey.erase(grey.begin(), grey.lower_bound(t - lag));
  }
  return out;
}

double percent(double x) { return 100 * x; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Movement detectors against ORB + RANSAC and chained one-frame steps, same frames, same scoring"};
  std::vector<std::string> drives;
  std::vector<std::string> methods{"klt"};
  std::string gold = "truth";
  bool json = false;
  app.add_option("DRIVE", drives, "Drive folders with a movement gold standard")->required();
  app.add_option("--methods", methods, "The project's methods to score beside the baselines")->delimiter(',');
  app.add_option("--gold", gold, "annotations, truth, or auto")->check(CLI::IsMember(goldMovementSourceNames()));
  app.add_flag("--json", json, "Machine-readable output");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<DriveMethodEstimates> all;
    for (const auto& dir : drives) {
      const Drive drive = Drive::open(dir);
      DriveMethodEstimates d = driveMovementGold(drive, parseGoldMovementSource(gold));
      std::vector<int> frames;
      for (const auto& g : d.gold) frames.push_back(g.frame);
      for (const auto& m : methods) d.byMethod[m] = visualMethodEstimates(drive, m, frames, {}, JobControl{});
      Baselines b = runBaselines(drive, frames, drive.movementLag());
      d.byMethod["orb-ransac"] = std::move(b.orb);
      d.byMethod["chained-steps"] = std::move(b.chained);
      all.push_back(std::move(d));
    }
    std::vector<std::string> columns = methods;
    columns.push_back("orb-ransac");
    columns.push_back("chained-steps");
    const MovementEvaluation ev = evaluateMovement(all, columns);
    if (json) {
      std::cout << ev.toJson().dump(2) << "\n";
      return 0;
    }
    std::printf("%-18s %-14s %6s %8s %8s %8s %6s %8s %8s %8s %8s\n", "drive", "method", "frames", "adj %", "exact %",
                "MAE px", "none", "err@5%", "err@10%", "AUCadj", "AUCexact");
    for (const MovementScore& s : ev.results)
      std::printf("%-18s %-14s %6d %8.1f %8.1f %8.2f %6d %8.1f %8.1f %8.2f %8.2f\n", s.drive.c_str(), s.method.c_str(),
                  s.frames, percent(s.errorAdjacent), percent(s.errorExact), s.maePx, s.noEstimate,
                  percent(s.confidence.errorShareLeast5), percent(s.confidence.errorShareLeast10),
                  s.confidence.aucAdjacent, s.confidence.aucExact);
  } catch (const std::exception& e) {
    std::cerr << "digihead_movement_baselines: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
