// digihead-cli bench: the pipeline's speed and memory, phase by phase, each
// figure beside its ratio to the JPEG-decode ceiling measured in the same run.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

#include "bench/pipeline_benchmark.h"
#include "commands.h"
#include "output_checks.h"
#include "drive/drive.h"
#include "synth/synthetic_drive.h"

namespace fs = std::filesystem;

namespace digihead::cli {

namespace {

cv::Size parseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || w < 64 || h < 48 || w > 8192 || h > 8192 || !in.eof())
    throw std::invalid_argument("--size '" + text + "' is not WIDTHxHEIGHT (64x48 to 8192x8192)");
  return {w, h};
}

// A scratch folder removed when the run ends, however it ends.
struct ScratchDir {
  fs::path path;
  explicit ScratchDir(const fs::path& parent) {
    std::random_device rd;
    path = parent / ("digihead-bench-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 100000));
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

void addBenchCommand(CLI::App& app) {
  struct Options {
    int frames = 1000, workers = 0;
    std::string size = "640x480", drive, keep, methods = "klt,thesis", tmp;
    bool json = false, noSweep = false, noClassifier = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("bench", "Speed and memory of each pipeline phase against the JPEG-decode ceiling");
  cmd->add_option("--frames", opt->frames, "Frames of the generated drive")->capture_default_str()->check(CLI::Range(20, 1000000));
  cmd->add_option("--size", opt->size, "Frame size of the generated drive")->capture_default_str();
  auto* d = cmd->add_option("--drive", opt->drive, "Measure this drive instead of generating one");
  cmd->add_option("--keep", opt->keep, "Generate the drive here and keep it (reused by a later run with --drive)")->excludes(d);
  cmd->add_option("--methods", opt->methods, "Detectors to time, comma-separated")->capture_default_str();
  cmd->add_option("--workers", opt->workers, "Threads (0 = all cores)");
  cmd->add_option("--tmp", opt->tmp, "Folder for scratch output (default: the system's temporary folder)");
  cmd->add_flag("--no-sweep", opt->noSweep, "Skip the sweep phases");
  cmd->add_flag("--no-classifier", opt->noClassifier, "Skip the appearance classifier phases");
  cmd->add_flag("--json", opt->json, "Figures as JSON on stdout (schema in docs/performance.md)");
  cmd->callback([opt] {
    refuseOutputsInDrives({opt->keep, opt->tmp}, {opt->drive});
    const fs::path tmpRoot = opt->tmp.empty() ? fs::temp_directory_path() : fs::path(opt->tmp);
    const ScratchDir scratch(tmpRoot);
    fs::path drivePath = opt->drive;
    if (drivePath.empty()) {
      drivePath = opt->keep.empty() ? scratch.path / "drive" : fs::path(opt->keep);
      SynthOptions so;
      so.style = SynthStyle::City;
      so.frames = opt->frames;
      so.size = parseSize(opt->size);
      so.seed = 1;
      so.routeSeed = 1;
      std::cerr << "generating a " << so.frames << "-frame " << opt->size << " city drive in " << drivePath << " ...\n";
      generateSyntheticDrive(so, drivePath, JobControl{});
    }
    const Drive drive = Drive::open(drivePath);
    PipelineBenchmarkOptions po;
    po.methods.clear();
    std::istringstream in(opt->methods);
    for (std::string m; std::getline(in, m, ',');) po.methods.push_back(m);
    if (po.methods.empty()) throw std::invalid_argument("--methods is empty");
    po.annotateMethod = po.methods.front();
    po.workers = opt->workers;
    po.sweep = !opt->noSweep;
    po.classifier = !opt->noClassifier;
    po.scratch = scratch.path / "annotate";
    fs::create_directories(po.scratch);
    JobControl job;
    const PipelineBenchmarkResult r = runPipelineBenchmark(drive, po, job);
    if (opt->json) std::cout << r.toJson().dump(1) << "\n";
    else std::cout << r.toText();
  });
}

}  // namespace digihead::cli
