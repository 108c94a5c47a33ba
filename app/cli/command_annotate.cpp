// digihead-cli annotate: the product's main job — auto-annotate a whole drive
// from Probability Grids and the detected movement of each frame.
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "interrupt_guard.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "pgrid/class_source.h"
#include "pgrid/drive_annotation.h"
#include "pgrid/grid_training.h"

namespace digihead::cli {

namespace {


}  // namespace

void addAnnotateCommand(CLI::App& app) {
  struct Options {
    std::string drive, pgrids, out, classes = "klt", trainClasses = "klt", mode = "shrink";
    std::vector<std::string> train;
    int cell = 5, workers = 0;
    double threshold = 0.9, subsample = 1.0;
    std::uint64_t seed = 1;
    bool confidence = false, overlay = false, json = false, quiet = false;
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
  cmd->add_option("--cell", opt->cell, "Cell size in pixels")->capture_default_str();
  cmd->add_option("--threshold", opt->threshold, "Threshold T in [0.5, 1)")->capture_default_str();
  cmd->add_option("--subsample", opt->subsample, "With --train: per-class sub-sample rate")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "With --train: sub-sample seed")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder (gets regions/NNNNNN.png)")->required();
  cmd->add_flag("--confidence", opt->confidence, "Also write confidence/NNNNNN.png (grid value × 255)");
  cmd->add_flag("--overlay", opt->overlay, "Also write overlay/NNNNNN.jpg previews");
  cmd->add_option("--workers", opt->workers, "Threads (0 = all cores)");
  cmd->add_flag("--json", opt->json, "Progress as JSON lines and the summary as JSON on stdout");
  cmd->add_flag("--quiet", opt->quiet, "No progress on stderr");
  cmd->callback([opt] {
    const auto t0 = std::chrono::steady_clock::now();
    const Drive drive = Drive::open(opt->drive);
    std::stop_source stopper;
    const InterruptGuard interrupt;
    // A signal handler may only set a flag; this thread turns it into a stop request.
    std::atomic<bool> finished{false};
    std::thread watcher([&] {
      while (!finished) {
        if (interrupt.interrupted()) stopper.request_stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    struct Restore {
      std::atomic<bool>& finished;
      std::thread& watcher;
      ~Restore() {
        finished = true;
        watcher.join();
      }
    } restore{finished, watcher};

    const bool tty = isatty(STDERR_FILENO);
    auto makeJob = [&](const std::string& stage) {
      JobControl job;
      job.stop = stopper.get_token();
      if (opt->quiet) return job;
      auto last = std::make_shared<std::atomic<long long>>(-1);
      auto mutex = std::make_shared<std::mutex>();
      job.progress = [=, json = opt->json](std::size_t done, std::size_t total) {
        const long long pct = total ? static_cast<long long>(100 * done / total) : 100;
        if (pct == last->load() && done != total) return;
        std::lock_guard lock(*mutex);
        if (pct <= last->load() && done != total) return;
        *last = pct;
        if (json)
          std::cout << nlohmann::json{{"stage", stage}, {"done", done}, {"total", total}}.dump() << std::endl;
        else if (tty) {
          const int w = 30, filled = static_cast<int>(w * pct / 100);
          std::cerr << "\r" << stage << " [" << std::string(static_cast<std::size_t>(filled), '#')
                    << std::string(static_cast<std::size_t>(w - filled), '.') << "] " << done << "/" << total << std::flush;
          if (done == total) std::cerr << "\n";
        }
      };
      return job;
    };

    PGridSet set;
    nlohmann::json training;
    if (!opt->pgrids.empty()) {
      set = PGridSet::load(opt->pgrids);
    } else {
      if (opt->train.empty()) throw std::invalid_argument("give --pgrids FILE or --train DRIVE...");
      std::vector<GridTrainingDrive> drives;
      for (const std::string& t : opt->train) {
        const Drive td = Drive::open(t);
        const std::vector<int> frames = AnnotationStore(td.annotationsDir()).maskFrames();
        drives.push_back({td.dir(), td.annotationsDir(), loadShifts(td, "annotations", frames),
                          loadShifts(td, opt->trainClasses, frames, makeJob("training classes"))});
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
    const FrameShifts shifts = loadShifts(drive, opt->classes, {}, makeJob("movement"));
    DriveAnnotationOptions ao;
    ao.cell = opt->cell;
    ao.threshold = opt->threshold;
    ao.confidence = opt->confidence;
    ao.overlay = opt->overlay;
    ao.workers = opt->workers;
    const DriveAnnotationResult r = annotateDrive(drive, set, shifts, opt->out, ao, makeJob("annotate"));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json perClass = nlohmann::json::object();
    for (const auto& [c, n] : r.framesPerClass) perClass[set.classifier().name(c)] = n;
    nlohmann::json summary{{"drive", drive.name()},
                           {"frames", r.frames},
                           {"frames_without_class", r.framesWithoutClass},
                           {"frames_per_class", perClass},
                           {"classes_from", opt->classes},
                           {"grid_mode", gridModeName(set.mode())},
                           {"shrink_frames", set.shrinkFrames()},
                           {"cell", opt->cell},
                           {"threshold", opt->threshold},
                           {"annotate_seconds", r.seconds},
                           {"total_seconds", seconds},
                           {"frames_per_second", r.seconds > 0 ? static_cast<double>(r.frames) / r.seconds : 0.0}};
    if (!training.is_null()) summary["training"] = training;
    writeFileAtomically(std::filesystem::path(opt->out) / "annotate.json", summary.dump(2) + "\n");
    if (opt->json) std::cout << summary.dump() << "\n";
    else
      std::cout << "annotated " << r.frames << " frames of " << drive.name() << " into " << opt->out << "/regions ("
                << r.framesWithoutClass << " without a movement estimate got the Center grid); "
                << static_cast<long long>(r.seconds > 0 ? r.frames / r.seconds : 0) << " frames/s writing, "
                << seconds << " s in all\n";
  });
}

}  // namespace digihead::cli
