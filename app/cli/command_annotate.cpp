// digihead-cli annotate: the product's main job — auto-annotate a whole drive
// from Probability Grids and the detected movement of each frame.
#include <chrono>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "annotate/frame_annotator.h"
#include "appearance/appearance_model.h"
#include "commands.h"
#include "command_progress.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "drive/output_guard.h"
#include "output_checks.h"
#include "pgrid/class_source.h"
#include "annotate/drive_annotation.h"
#include "eval/grid_training.h"
#include "movement/horizon_estimation.h"

namespace digihead::cli {

void addAnnotateCommand(CLI::App& app) {
  struct Options {
    std::string drive, pgrids, out, classes = "klt", trainClasses = "klt", mode = "shrink", range, annotator = "grid", model;
    std::vector<std::string> train;
    int cell = 5, workers = 0;
    double threshold = 0.9, subsample = 1.0;
    std::uint64_t seed = 1;
    bool confidence = false, overlay = false, json = false, quiet = false, strict = false, overwrite = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("annotate", "Auto-annotate every frame of a drive with Probability Grids (thesis 5.2)");
  cmd->add_option("DRIVE", opt->drive, "Drive to annotate")->required();
  auto* pg = cmd->add_option("--pgrids", opt->pgrids, "Grid set from build-grids");
  auto* tr = cmd->add_option("--train", opt->train, "Build the grids from these drives' hand annotations instead");
  pg->excludes(tr);
  cmd->add_option("--method,--classes", opt->classes,
                  "Class of each frame: a detector (klt, thesis), 'annotations', 'truth', or a detection CSV")
      ->capture_default_str();
  cmd->add_option("--train-classes", opt->trainClasses,
                  "With --train: class of a training frame without a hand dot (detector, truth or CSV)")
      ->capture_default_str();
  cmd->add_option("--grid-mode", opt->mode, "With --train: thesis, single or shrink")->capture_default_str();
  cmd->add_option("--annotator", opt->annotator,
                  "grid (Probability Grids), classifier or combined (an appearance model from train-appearance)")
      ->capture_default_str();
  cmd->add_option("--model", opt->model, "With --annotator classifier|combined: the model file");
  cmd->add_option("--cell", opt->cell, "Cell size in pixels (1-255)")->capture_default_str();
  cmd->add_option("--threshold", opt->threshold, "Threshold T in [0.5, 1)")->capture_default_str();
  cmd->add_option("--subsample", opt->subsample, "With --train: per-class sub-sample rate in (0, 1]")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "With --train: sub-sample seed")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder (gets regions/NNNNNN.png); never inside a drive's annotations/ or truth/")
      ->required();
  cmd->add_flag("--overwrite", opt->overwrite, "Replace the files an earlier run left in --out (default: refuse)");
  cmd->add_flag("--confidence", opt->confidence, "Also write confidence/NNNNNN.png (grid value × 255)");
  cmd->add_flag("--overlay", opt->overlay, "Also write overlay/NNNNNN.jpg previews");
  cmd->add_option("--workers", opt->workers, "Threads (0 = all cores)");
  cmd->add_option("--range", opt->range,
                  "Only frames A..B-1 (half-open A:B, either end may be empty): shards that tile a drive give exactly "
                  "the files of one run");
  cmd->add_flag("--json", opt->json, "Progress as JSON lines and the summary as JSON on stdout");
  cmd->add_flag("--quiet", opt->quiet, "No progress on stderr");
  cmd->add_flag("--strict", opt->strict,
                "A frame that cannot be decoded is fatal (default: it is reported, its movement and preview are skipped, "
                "and it gets the Center grid)");
  cmd->callback([opt] {
    // Checked before any work, naming the option (exit 1 like every other error).
    if (!(opt->threshold >= 0.5 && opt->threshold < 1))
      throw std::invalid_argument("--threshold " + std::to_string(opt->threshold) + " is outside [0.5, 1)");
    if (opt->cell < 1 || opt->cell > 255) throw std::invalid_argument("--cell must be 1 to 255 pixels");
    if (!(opt->subsample > 0 && opt->subsample <= 1)) throw std::invalid_argument("--subsample must be in (0, 1]");
    if (opt->workers < 0) throw std::invalid_argument("--workers must be 0 (all cores) or more");
    std::vector<std::string> readDrives = opt->train;
    readDrives.push_back(opt->drive);
    refuseOutputsInDrives({opt->out}, readDrives);
    // Only what this run writes may be replaced, and only when asked.
    auto refuseToReplace = [&](const std::vector<int>& frames, const std::string& summaryName) {
      if (!opt->overwrite)
        checkNoFileToReplace(annotateOutputFiles(opt->out, frames, opt->confidence, opt->overlay, summaryName), "--overwrite");
    };
    const ClassSource classes = parseClassSource(opt->classes), trainClasses = parseClassSource(opt->trainClasses);
    const auto t0 = std::chrono::steady_clock::now();
    const Drive drive = Drive::open(opt->drive);
    const CommandProgress progress(CommandProgress::styleFor(opt->json, opt->quiet));
    auto makeJob = [&](const std::string& stage) { return progress.stage(stage); };

    // What annotates: the grids (from a file, or built from --train) or an appearance model.
    const Annotator kind = annotatorFromName(opt->annotator);
    std::unique_ptr<FrameAnnotator> annotator;
    PGridSet set;
    nlohmann::json training;
    if (kind == Annotator::Grid) {
      if (opt->pgrids.empty() && opt->train.empty()) throw std::invalid_argument("give --pgrids FILE or --train DRIVE...");
    } else {
      if (opt->model.empty()) throw std::invalid_argument("--annotator " + opt->annotator + " needs --model FILE (from train-appearance)");
      if (!opt->pgrids.empty() || !opt->train.empty())
        throw std::invalid_argument("--annotator " + opt->annotator + " takes --model, not --pgrids or --train");
    }
    DriveAnnotationOptions ao;
    ao.range = parseFrameRange(opt->range);
    const std::vector<int> frames = drive.openFrames()->presentFrames(ao.range);
    if (frames.empty()) throw std::invalid_argument("--range " + opt->range + " holds none of the drive's frames");
    // Shards write side by side into one folder: each its own summary.
    const std::string summaryName =
        ao.range.whole() ? "annotate.json"
                         : "annotate-" + std::to_string(ao.range.begin.value_or(std::numeric_limits<int>::min())) + "-" +
                               std::to_string(ao.range.end.value_or(std::numeric_limits<int>::max())) + ".json";
    refuseToReplace(frames, summaryName);
    // The camera the grids or model were trained on: a file's geometry
    // sidecar (else its frame centre), or the first training drive's.
    std::optional<CameraGeometry> reference;
    if (kind != Annotator::Grid) {
      AppearanceModel model = AppearanceModel::load(opt->model);
      reference = loadGeometrySidecar(opt->model);
      if (!reference && model.hasPrior()) reference = CameraGeometry::frameCentre(model.frameSize());
      annotator = makeAppearanceAnnotator(std::move(model), kind, opt->threshold);
    } else {
      if (!opt->pgrids.empty()) {
        set = PGridSet::load(opt->pgrids);
        reference = loadGeometrySidecar(opt->pgrids).value_or(CameraGeometry::frameCentre(set.size()));
      } else {
        reference = referenceCameraGeometry(Drive::open(opt->train.front()), drive, {}, makeJob("training horizon"));
        std::vector<GridTrainingDrive> drives;
        for (const std::string& t : opt->train) {
          const Drive td = Drive::open(t);
          const std::vector<int> masked = AnnotationStore(td.annotationsDir()).maskFrames();
          drives.push_back({td.dir(), td.annotationsDir(), handDotShifts(td),
                            loadShifts(td, trainClasses, masked, makeJob("training classes"))});
        }
        GridTrainingOptions to;
        to.subsample = opt->subsample;
        to.seed = opt->seed;
        to.mode = gridModeFromName(opt->mode);
        to.cell = opt->cell;
        const GridTrainingResult r = trainPGridSet(drives, to, makeJob("grids"));
        set = r.set;
        training = {{"frames", r.framesUsed}, {"frames_without_class", r.framesWithoutClass}, {"mode", opt->mode},
                    {"shrink_frames", set.shrinkFrames()}};
      }
      annotator = makeGridAnnotator(set, {opt->cell, opt->threshold, {}});
    }
    nlohmann::json geometry;
    if (reference) {
      const CameraGeometry own = driveCameraGeometryFor(*reference, drive, {}, makeJob("horizon"));
      if (needsAlignment(*reference, own)) annotator = makeAlignedAnnotator(std::move(annotator), FrameAlignment(*reference, own));
      geometry = {{"reference", reference->toJson()}, {"drive", own.toJson()}, {"aligned", needsAlignment(*reference, own)}};
    }
    annotator->checkFrameSize(drive.frameSize());  // before the movement, which takes longer

    UnreadableFrames unreadable(opt->strict ? UnreadableFramePolicy::Fail : UnreadableFramePolicy::Skip);
    const FrameShifts shifts = loadShifts(drive, classes, ao.range.whole() ? std::vector<int>{} : frames, makeJob("movement"),
                                          &unreadable);
    ao.unreadable = &unreadable;
    ao.confidence = opt->confidence;
    ao.overlay = opt->overlay;
    ao.workers = opt->workers;
    const DriveAnnotationResult r = annotateDrive(drive, *annotator, shifts, opt->out, ao, makeJob("annotate"));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json perClass = nlohmann::json::object();
    for (const auto& [c, n] : r.framesPerClass) perClass[annotator->classifier().name(c)] = n;
    nlohmann::json summary{{"drive", drive.name()},
                           {"frames", r.frames},
                           {"frames_without_class", r.framesWithoutClass},
                           {"frames_unreadable", r.framesUnreadable},
                           {"frames_per_class", perClass},
                           {"classes_from", opt->classes},
                           {"annotator", opt->annotator},
                           {"threshold", opt->threshold},
                           {"annotate_seconds", r.seconds},
                           {"total_seconds", seconds},
                           {"frames_per_second", r.seconds > 0 ? static_cast<double>(r.frames) / r.seconds : 0.0}};
    if (kind == Annotator::Grid) {
      summary["grid_mode"] = gridModeName(set.mode());
      summary["shrink_frames"] = set.shrinkFrames();
      summary["cell"] = opt->cell;
    } else {
      summary["model"] = opt->model;
    }
    if (!training.is_null()) summary["training"] = training;
    if (!geometry.is_null()) summary["camera_geometry"] = geometry;
    if (!opt->range.empty()) summary["range"] = opt->range;
    nlohmann::json skipped = nlohmann::json::array();
    for (const auto& f : unreadable.skipped()) skipped.push_back({{"frame", f.frame}, {"file", f.file}, {"reason", f.reason}});
    summary["skipped_frames"] = skipped;
    if (unreadable.count() > 0) std::cerr << "warning: " << unreadable.summary() << "\n";
    writeFileAtomically(std::filesystem::path(opt->out) / summaryName, summary.dump(2) + "\n");
    if (opt->json) std::cout << summary.dump() << "\n";
    else
      std::cout << "annotated " << r.frames << " frames of " << drive.name() << " with the " << opt->annotator << " into "
                << opt->out << "/regions (" << r.framesWithoutClass << " without a movement estimate were taken as Center); "
                << static_cast<long long>(r.seconds > 0 ? r.frames / r.seconds : 0) << " frames/s, " << seconds
                << " s in all\n";
  });
}

}  // namespace digihead::cli
