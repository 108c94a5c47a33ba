// digihead-cli build-grids: Probability Grids from hand annotations (thesis 5.1).
#include <stdexcept>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "movement/horizon_estimation.h"
#include "command_progress.h"
#include "commands.h"
#include "output_checks.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "pgrid/class_source.h"
#include "eval/grid_training.h"

namespace digihead::cli {

void addBuildGridsCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> drives;
    std::string out, classes = "klt", mode = "shrink", render;
    double subsample = 1.0;
    std::uint64_t seed = 1;
    int cell = 5;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("build-grids", "Build a Probability Grid per movement class from hand annotations");
  cmd->add_option("DRIVE", opt->drives, "Drives whose annotations/regions train")->required();
  cmd->add_option("--out", opt->out, "Grid set file to write (.pgrids)")->required();
  cmd->add_option("--classes", opt->classes,
                  "Class of a frame without a hand dot: a detector (klt, thesis), truth, or a detection CSV")
      ->capture_default_str();
  cmd->add_option("--grid-mode", opt->mode, "thesis, single or shrink (k by cross-validation)")->capture_default_str();
  cmd->add_option("--subsample", opt->subsample, "Per-class sub-sample rate")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Sub-sample seed")->capture_default_str();
  cmd->add_option("--cell", opt->cell, "Cell size for rendering and cross-validation")->capture_default_str();
  cmd->add_option("--render", opt->render, "Write one PNG per class (red 0, purple 0.5, blue 1) into this folder");
  cmd->add_flag("--json", opt->json, "Summary as JSON on stdout");
  cmd->callback([opt] {
    if (opt->cell < 1 || opt->cell > 255) throw std::invalid_argument("--cell must be 1 to 255");
    if (!(opt->subsample > 0 && opt->subsample <= 1)) throw std::invalid_argument("--subsample must be in (0, 1]");
    const ClassSource classes = parseClassSource(opt->classes);
    refuseOutputsInDrives({opt->out, opt->render}, opt->drives);
    const CommandProgress progress(CommandProgress::Style::Bar);
    std::vector<GridTrainingDrive> drives;
    for (const std::string& t : opt->drives) {
      const Drive d = Drive::open(t);
      const std::vector<int> frames = AnnotationStore(d.annotationsDir()).maskFrames();
      drives.push_back({d.dir(), d.annotationsDir(), handDotShifts(d), loadShifts(d, classes, frames, progress.stage("classes of " + d.name()))});
    }
    GridTrainingOptions to;
    to.subsample = opt->subsample;
    to.seed = opt->seed;
    to.mode = gridModeFromName(opt->mode);
    to.cell = opt->cell;
    const GridTrainingResult r = trainPGridSet(drives, to, progress.stage("grids"));
    if (r.set.empty()) throw std::invalid_argument("no hand-annotated frame with a movement class: nothing to build grids from");
    r.set.save(opt->out);
    // The camera the grids were painted on, for drives of another camera (annotate).
    const CameraGeometry geometry = driveCameraGeometry(Drive::open(opt->drives.front()), {}, progress.stage("horizon"));
    saveGeometrySidecar(opt->out, geometry);
    nlohmann::json perClass = nlohmann::json::object();
    for (const auto& [c, n] : r.framesPerClass) perClass[r.set.classifier().name(c)] = n;
    if (!opt->render.empty()) {
      std::filesystem::create_directories(opt->render);
      const CellLayout layout{r.set.size(), opt->cell};
      for (int i = 0; i < r.set.classifier().classCount(); ++i) {
        const MovementClass c = r.set.classifier().fromIndex(i);
        const cv::Mat img = expandCells(renderValues(cellValues(r.set.effectiveCells(c, opt->cell), layout, GridWeights{})), layout);
        std::vector<unsigned char> png;
        cv::imencode(".png", img, png);
        writeFileAtomically(std::filesystem::path(opt->render) / (r.set.classifier().name(c) + ".png"), png);
      }
    }
    const nlohmann::json j{{"out", opt->out}, {"camera_geometry", geometry.toJson()},
                           {"frames", r.framesUsed},
                           {"frames_without_class", r.framesWithoutClass},
                           {"frames_per_class", perClass},
                           {"mode", gridModeName(r.set.mode())},
                           {"shrink_frames", r.set.shrinkFrames()},
                           {"width", r.set.size().width},
                           {"height", r.set.size().height}};
    if (opt->json) std::cout << j.dump(2) << "\n";
    else {
      std::cout << "built grids from " << r.framesUsed << " frames (" << r.framesWithoutClass << " without a class left out), mode "
                << gridModeName(r.set.mode());
      if (r.set.mode() == GridMode::Shrink) std::cout << " (k = " << r.set.shrinkFrames() << " by cross-validation)";
      std::cout << " -> " << opt->out << "\n  per class: " << perClass.dump() << "\n";
    }
  });
}

}  // namespace digihead::cli
