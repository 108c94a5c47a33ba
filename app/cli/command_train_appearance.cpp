// digihead-cli train-appearance: a Crayons-style appearance classifier from
// the painted frames of drives (docs/appearance.md).
#include <chrono>
#include <iostream>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "movement/horizon_estimation.h"
#include "annotate/drive_annotation.h"
#include "appearance/appearance_training.h"
#include "appearance_forest_options.h"
#include "command_progress.h"
#include "commands.h"
#include "output_checks.h"
#include "drive/drive.h"
#include "drive/frame_source.h"
#include "drive/output_guard.h"
#include "pgrid/class_source.h"
#include "pgrid/frame_subsample.h"

namespace digihead::cli {

void addTrainAppearanceCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> train;
    std::string out, masks = "annotations", classes = "klt", annotateDrive, annotateOut;
    double subsample = 1.0, threshold = 0.9;
    std::uint64_t seed = 1;
    int block = 5;
    AppearanceForestOptions forest;
    bool json = false, confidence = false, overwrite = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("train-appearance", "Train the appearance classifier from painted frames");
  cmd->add_option("--train", opt->train, "Drives whose painted masks train")->required();
  cmd->add_option("--out", opt->out, "Model file to write")->required();
  cmd->add_option("--masks", opt->masks, "Masks that train: annotations (painted) or truth (every frame, synthetic drives)")
      ->capture_default_str();
  cmd->add_option("--classes", opt->classes, "Class of a frame without a hand dot: a detector (klt, thesis), truth, or a CSV")
      ->capture_default_str();
  cmd->add_option("--subsample", opt->subsample, "Per-class rate of the painted frames used (seeded)")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed of the sub-sample, the sample reservoir and the forest")->capture_default_str();
  cmd->add_option("--block", opt->block, "Block size in pixels")->capture_default_str();
  opt->forest.addTo(cmd);
  cmd->add_option("--annotate-drive", opt->annotateDrive, "Then annotate this drive with the model (speed check)");
  cmd->add_option("--annotate-out", opt->annotateOut, "Folder for --annotate-drive's regions/ and confidence/");
  cmd->add_option("--threshold", opt->threshold, "Threshold for --annotate-drive")->capture_default_str();
  cmd->add_flag("--confidence", opt->confidence, "With --annotate-drive: also write confidence/NNNNNN.png");
  cmd->add_flag("--overwrite", opt->overwrite, "Replace the files an earlier run left in --annotate-out (default: refuse)");
  cmd->add_flag("--json", opt->json, "Summary as JSON on stdout");
  cmd->callback([opt] {
    const MaskSource masks = parseMaskSource(opt->masks);
    const ClassSource classes = parseClassSource(opt->classes);
    if (!(opt->subsample > 0 && opt->subsample <= 1)) throw std::invalid_argument("--subsample must be in (0, 1]");
    if (opt->block < 1 || opt->block > 64) throw std::invalid_argument("--block must be 1 to 64");
    if (opt->annotateDrive.empty() != opt->annotateOut.empty())
      throw std::invalid_argument("--annotate-drive and --annotate-out go together");
    std::vector<std::string> readDrives = opt->train;
    readDrives.push_back(opt->annotateDrive);
    refuseOutputsInDrives({opt->out, opt->annotateOut}, readDrives);
    // Only what this run writes may be replaced, and only when asked: checked before the training.
    if (!opt->annotateDrive.empty() && !opt->overwrite)
      checkNoFileToReplace(annotateOutputFiles(opt->annotateOut, Drive::open(opt->annotateDrive).openFrames()->presentFrames(),
                                               opt->confidence, false, ""),
                           "--overwrite");
    const AppearanceOptions ao = opt->forest.appearance(opt->block, opt->seed);
    const MovementClassifier classifier;
    // Frames and classes as build-grids takes them; a per-class sub-sample over all drives.
    const CommandProgress progress(CommandProgress::Style::Bar);
    std::vector<AppearanceTrainingDrive> drives;
    std::map<MovementClass, std::vector<std::size_t>> byClass;
    std::vector<std::pair<std::size_t, AppearanceDriveFrame>> all;
    std::size_t withoutClass = 0;
    for (const std::string& t : opt->train) {
      const Drive d = Drive::open(t);
      const std::filesystem::path store = maskFolder(d, masks);
      const std::vector<int> frames = AnnotationStore(store).maskFrames();
      const int width = d.frameSize().width;
      std::size_t missing = 0;
      for (const ClassifiedFrame& cf : classifyFrames(frames, handDotShifts(d), loadShifts(d, classes, frames, progress.stage("classes of " + d.name())),
                                                      classifier, width, &missing)) {
        byClass[cf.cls].push_back(all.size());
        all.push_back({drives.size(), {cf.frame, cf.cls}});
      }
      withoutClass += missing;
      drives.push_back({d.dir(), store, {}});
    }
    if (all.empty()) throw std::invalid_argument("no painted frame with a movement class: nothing to train from");
    for (const auto& [c, items] : subsampleByClass(byClass, opt->subsample, opt->seed))
      for (std::size_t i : items) drives[all[i].first].frames.push_back(all[i].second);
    for (auto& d : drives)
      std::sort(d.frames.begin(), d.frames.end(), [](const auto& a, const auto& b) { return a.frame < b.frame; });

    const JobControl job = progress.stage("train");
    AppearanceTrainingStats stats;
    const auto t0 = std::chrono::steady_clock::now();
    const AppearanceModel model = trainAppearance(drives, ao, job, &stats, classifier.options());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    model.save(opt->out);
    // The camera the model was painted on, for drives of another camera (annotate).
    const CameraGeometry geometry = driveCameraGeometry(Drive::open(opt->train.front()), {}, progress.stage("horizon"));
    saveGeometrySidecar(opt->out, geometry);
    nlohmann::json j{{"out", opt->out},
                     {"camera_geometry", geometry.toJson()},
                     {"frames", stats.frames},
                     {"frames_without_class", withoutClass},
                     {"safe_offered", stats.safeOffered},
                     {"unsafe_offered", stats.unsafeOffered},
                     {"safe_kept", stats.safeKept},
                     {"unsafe_kept", stats.unsafeKept},
                     {"learner", appearanceLearnerName(model.learner())},
                     {"features", model.features().names()},
                     {"trees", model.learner() == AppearanceLearner::Boosted ? model.boosted().rounds() : model.forest().treeCount()},
                     {"nodes", model.forest().nodeCount()},
                     {"smooth", model.smoothRadius()},
                     {"calibrated", model.calibration().fitted},
                     {"feature_seconds", stats.featureSeconds},
                     {"forest_seconds", stats.forestSeconds},
                     {"seconds", seconds}};
    if (!opt->annotateDrive.empty()) {
      const Drive d = Drive::open(opt->annotateDrive);
      const std::unique_ptr<FrameSource> src = d.openFrames();
      const FrameShifts shifts = loadShifts(d, classes, src->presentFrames(), progress.stage("movement"));
      DriveAnnotationOptions o;
      o.confidence = opt->confidence;
      const DriveAnnotationResult r =
          annotateDrive(d, *makeAppearanceAnnotator(model, Annotator::Classifier, opt->threshold), shifts, opt->annotateOut, o, progress.stage("annotate"));
      j["annotate"] = {{"frames", r.frames},
                       {"frames_without_class", r.framesWithoutClass},
                       {"seconds", r.seconds},
                       {"frames_per_second", r.seconds > 0 ? static_cast<double>(r.frames) / r.seconds : 0.0}};
    }
    if (opt->json) std::cout << j.dump(2) << "\n";
    else {
      std::cout << "trained on " << stats.frames << " frames (" << withoutClass << " without a class left out): "
                << stats.safeKept << " safe + " << stats.unsafeKept << " unsafe samples of " << stats.safeOffered << " + "
                << stats.unsafeOffered << " labelled blocks; " << model.features().size() << " features " << stats.featureSeconds
                << " s, " << appearanceLearnerName(model.learner()) << " " << stats.forestSeconds << " s ("
                << (model.learner() == AppearanceLearner::Boosted ? model.boosted().rounds() : model.forest().treeCount())
                << (model.learner() == AppearanceLearner::Boosted ? " rounds" : " trees")
                << (model.calibration().fitted ? ", calibrated out of fold" : "") << ") -> " << opt->out << "\n";
      if (j.contains("annotate"))
        std::cout << "annotated " << j["annotate"]["frames"] << " frames in " << j["annotate"]["seconds"] << " s ("
                  << j["annotate"]["frames_per_second"] << " frames/s, decode + features + forest + PNG writes) -> "
                  << opt->annotateOut << "\n";
    }
  });
}

}  // namespace digihead::cli
