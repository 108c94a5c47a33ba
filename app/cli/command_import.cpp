#include <iostream>
#include <memory>

#include "commands.h"
#include "output_checks.h"
#include "common/error.h"
#include "interop/image_folder_import.h"
#include "record/drive_importer.h"

namespace digihead::cli {

void addImportCommand(CLI::App& app) {
  struct Options {
    ImportParams p;
    std::string video, images, imu, out, format = "auto", timeUnit = "auto", accelUnit = "auto";
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("import", "Make a drive from a dash-cam/phone video and a phone's sensor log, or a folder of images");
  auto* video = cmd->add_option("--video", opt->video, "Video file (kept as it is unless --extract)");
  auto* images = cmd->add_option("--images", opt->images,
                                 "Instead of --video: a folder of .jpg/.png images, any names, taken in natural order (img2 before "
                                 "img10); OUT/frame_names.csv records which became which frame");
  video->excludes(images);
  cmd->add_option("--imu", opt->imu, "Accelerometer log (CSV; see docs/formats.md for the layouts)");
  cmd->add_option("--imu-format", opt->format, "Log layout")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "time-xyz", "named", "sensor-logger", "phyphox"}));
  cmd->add_option("--imu-time-unit", opt->timeUnit, "Unit of the log's time column")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "s", "ms", "us", "ns"}));
  cmd->add_option("--imu-accel-unit", opt->accelUnit, "Unit of the log's accelerations")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "ms2", "g"}));
  cmd->add_option("--offset-ms", opt->p.offsetMs,
                  "Video time (ms) of the log's first sample; positive = the log started after the video")
      ->capture_default_str();
  cmd->add_option("--lateral-axis", opt->p.lateralAxis, "Logger axis pointing to the vehicle's right: x, y, z, -x, -y, -z, auto")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "x", "y", "z", "-x", "-y", "-z"}));
  cmd->add_flag("--extract", opt->p.extract, "Decode the video to frames/%06d.jpg instead of keeping the video");
  cmd->add_flag("--symlink", opt->p.symlink, "Link to the video instead of hard-linking or copying it");
  cmd->add_flag("--one-per-frame", opt->p.onePerFrame, "accel.csv gets one gap-filled row per frame, not every sample");
  cmd->add_option("--fps", opt->p.fps, "Frame rate (default: the video's)");
  cmd->add_option("--quality", opt->p.jpegQuality, "JPEG quality for --extract")->capture_default_str()->check(CLI::Range(0, 100));
  cmd->add_option("--out", opt->out, "New drive folder (must not exist or be empty)")->required();
  cmd->add_option("--name", opt->p.name, "Drive name (default: the folder's name)");
  cmd->add_flag("--json", opt->json, "Print what was imported as JSON on stdout");
  cmd->callback([opt] {
    if (!opt->images.empty()) {
      if (!opt->imu.empty()) throw std::invalid_argument("--images takes no --imu (the images carry no clock)");
      refuseOutputsInDrives({opt->out}, {});
      ImageFolderImportParams ip;
      ip.images = opt->images;
      ip.out = opt->out;
      ip.name = opt->p.name;
      ip.fps = opt->p.fps > 0 ? opt->p.fps : 30;
      const ImageFolderImportResult r = importImageFolder(ip);
      if (opt->json) {
        std::cout << nlohmann::json{{"frames", r.frames}, {"storage", "images"}, {"names", r.namesCsv.string()}}.dump(2) << "\n";
        return;
      }
      std::cout << "imported     " << ip.out.string() << " (images, " << r.frames << " frames at " << ip.fps
                << " fps); frame names in " << r.namesCsv.string() << "\n";
      return;
    }
    if (opt->video.empty()) throw std::invalid_argument("give --video FILE or --images DIR");
    ImportParams p = opt->p;
    p.video = opt->video;
    p.imu = opt->imu;
    p.out = opt->out;
    p.imuParams.layout = parseSensorLogLayout(opt->format);
    p.imuParams.timeUnit = parseSensorTimeUnit(opt->timeUnit);
    p.imuParams.accelUnit = opt->accelUnit == "g"     ? SensorAccelUnit::StandardGravity
                            : opt->accelUnit == "ms2" ? SensorAccelUnit::MetresPerSecond2
                                                      : SensorAccelUnit::Auto;
    refuseOutputsInDrives({opt->out}, {});  // reads no drive: only a drive --out may lie in
    const ImportResult r = importDrive(p);
    if (opt->json) {
      std::cout << r.toJson().dump(2) << "\n";
      return;
    }
    std::cout << "imported     " << p.out.string() << " (" << r.storage << ", " << r.frames << " frames at " << r.fps << " fps)\n";
    if (r.logSamples > 0)
      std::cout << "sensor log   " << r.logSamples << " samples (" << r.log.layout << ", time '" << r.log.timeColumn << "' in "
                << r.log.timeUnit << "); " << r.samplesWritten << " rows written, " << r.samplesBeforeVideo
                << " before the video, " << r.samplesAfterVideo << " after it\n"
                << "lateral axis " << r.lateral.name() << (r.lateral.estimated ? " (estimated: check the sign)" : "") << "\n";
  });
}

}  // namespace digihead::cli
