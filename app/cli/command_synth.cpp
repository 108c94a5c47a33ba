#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "output_checks.h"
#include "synth/preview_montage.h"
#include "synth/synthetic_drive.h"

namespace digihead::cli {

void addSynthCommand(CLI::App& app) {
  struct Options {
    SynthOptions synth;
    std::string style = "city", conditions = "day", size = "640x480", out, preview;
    std::uint64_t routeSeed = 0;
    bool routeSeedSet = false;
    int threads = 0;
    bool dryRun = false, json = false, quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("synth", "Render a synthetic drive with exact ground truth (see docs/synthetic_drives.md)");
  cmd->add_option("--style", opt->style, "city, mountain or suburb")->check(CLI::IsMember({"city", "mountain", "suburb"}));
  cmd->add_option("--conditions", opt->conditions, "Suburb only: day, dusk or wet")
      ->check(CLI::IsMember({"day", "dusk", "wet"}))
      ->capture_default_str();
  cmd->add_option("--frames", opt->synth.frames, "Number of frames")->capture_default_str();
  cmd->add_option("--size", opt->size, "Frame size WxH")->capture_default_str();
  cmd->add_option("--seed", opt->synth.seed, "Seed of the drive: driving, traffic, sensor noise, annotator")->capture_default_str();
  cmd->add_option_function<std::uint64_t>("--route-seed", [opt](std::uint64_t v) { opt->synth.routeSeed = v; },
                                          "Seed of the road and its scenery (default: --seed)");
  cmd->add_flag("--reverse", opt->synth.reverse, "Drive the same route the other way");
  cmd->add_option("--camera-yaw", opt->synth.cameraYawDeg, "Camera yaw on its mount, degrees, positive = left")->capture_default_str();
  cmd->add_option("--camera-pitch", opt->synth.cameraPitchDeg, "Camera pitch, degrees, positive = up")->capture_default_str();
  cmd->add_option("--camera-height", opt->synth.cameraHeight, "Camera height above the road, metres")->capture_default_str();
  cmd->add_option("--camera-lateral", opt->synth.cameraLateral, "Camera offset from the vehicle centre, metres, positive = right")
      ->capture_default_str();
  cmd->add_option("--fov", opt->synth.fovDeg, "Horizontal field of view, degrees")->capture_default_str();
  cmd->add_option("--fps", opt->synth.fps, "Frames per second")->capture_default_str();
  cmd->add_option("--lag", opt->synth.movementLag, "Movement lag in frames")->capture_default_str();
  cmd->add_option("--jpeg-quality", opt->synth.jpegQuality, "JPEG quality of the frames")->capture_default_str();
  cmd->add_option("--name", opt->synth.name, "Drive name (default from style and seeds)");
  cmd->add_option("--threads", opt->threads, "Worker threads (0 = all cores); the output does not depend on it");
  cmd->add_flag("--dry-run", opt->dryRun, "Render and encode only, write nothing (to measure speed)");
  cmd->add_option("--preview", opt->preview, "Also write a PNG of a few frames beside their truth masks");
  cmd->add_flag("--json", opt->json, "Print the run report as JSON");
  cmd->add_flag("--quiet", opt->quiet, "No progress on stderr");
  cmd->add_option("--out", opt->out, "Output drive folder");
  cmd->callback([opt] {
    SynthOptions& s = opt->synth;
    s.style = synthStyleFromString(opt->style);
    s.conditions = synthConditionsFromString(opt->conditions);
    int w = 0, h = 0;
    char x = 0;
    std::istringstream in(opt->size);
    if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !in.eof()) throw std::invalid_argument("--size must look like 640x480");
    s.size = {w, h};
    if (opt->out.empty() && !opt->dryRun) throw std::invalid_argument("--out is required (or --dry-run)");
    refuseOutputsInDrives({opt->out, opt->preview}, {});  // reads no drive: only a drive the outputs lie in
    JobControl job;
    if (!opt->quiet)
      job.progress = [last = std::make_shared<std::atomic<int>>(-1)](std::size_t done, std::size_t total) {
        const int pct = static_cast<int>(100 * done / std::max<std::size_t>(1, total));
        if (pct / 10 != last->exchange(pct / 10)) std::fprintf(stderr, "\rsynth: %3d%%", pct);
      };
    SynthRun run;
    run.threads = opt->threads;
    run.writeFiles = !opt->dryRun;
    const SynthReport r = generateSyntheticDrive(s, opt->out, job, run);
    if (!opt->quiet) std::fprintf(stderr, "\n");
    if (!opt->preview.empty() && !opt->dryRun) writePreviewMontage(opt->out, opt->preview);
    nlohmann::json j = {{"frames", r.frames},
                        {"threads", r.threads},
                        {"wall_seconds", r.wallSeconds},
                        {"plan_seconds", r.planSeconds},
                        {"frame_loop_seconds", r.renderSeconds},
                        {"frames_per_second", r.framesPerSecond()},
                        {"files_written", run.writeFiles},
                        {"distance_m", r.distanceMetres},
                        {"annotated_frames", r.annotatedFrames},
                        {"truth_dots", r.truthDots},
                        {"truth_dots_outside_frame", r.truthDotsOutside},
                        {"accel_samples", r.accelSamples},
                        {"frames_without_accel", r.framesWithoutAccel},
                        {"frames_with_several_accel", r.framesWithSeveralAccel}};
    if (opt->json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("%d frames %dx%d in %.2f s (frame loop %.2f s on %d threads: %.1f frames/s%s)\n", r.frames, s.size.width,
                  s.size.height, r.wallSeconds, r.renderSeconds, r.threads, r.framesPerSecond(),
                  run.writeFiles ? ", files included" : ", render+encode only");
      std::printf("distance %.0f m, %d hand-annotated frames, %d truth dots (%d outside the frame), %zu accel samples "
                  "(%d frames without, %d with several)\n",
                  r.distanceMetres, r.annotatedFrames, r.truthDots, r.truthDotsOutside, r.accelSamples, r.framesWithoutAccel,
                  r.framesWithSeveralAccel);
    }
  });
}

}  // namespace digihead::cli
