// digihead-cli export: a drive's region masks in the formats other tools read.
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command_progress.h"
#include "commands.h"
#include "interop/label_export.h"
#include "output_checks.h"

namespace digihead::cli {

void addExportCommand(CLI::App& app) {
  struct Options {
    std::string drive, autoDir, source = "hand", format, out;
    double tolerance = 1.0;
    int workers = 0;
    bool overwrite = false, quiet = false, json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "Export region masks as COCO, CVAT masks, Pascal VOC, Cityscapes or labelme labels");
  cmd->add_option("DRIVE", opt->drive, "Drive whose masks to export (hand annotations, frame size and names)")->required();
  cmd->add_option("--format", opt->format, "coco, cvat, voc, cityscapes or labelme")
      ->required()
      ->check(CLI::IsMember({"coco", "cvat", "voc", "cityscapes", "labelme"}));
  cmd->add_option("--source", opt->source, "hand (annotations/regions), auto (--auto DIR) or both (into OUT/hand and OUT/auto)")
      ->capture_default_str()
      ->check(CLI::IsMember({"hand", "auto", "both"}));
  cmd->add_option("--auto", opt->autoDir,
                  "Auto-annotations: the --out folder of annotate (regions/, confidence/); default DRIVE/auto, the "
                  "workbench's Annotate Drive, when it exists");
  cmd->add_option("--out", opt->out, "Output folder; never inside a drive's annotations/ or truth/")->required();
  cmd->add_option("--tolerance", opt->tolerance, "labelme: polygon simplification tolerance in pixels (approxPolyDP)")
      ->capture_default_str();
  cmd->add_option("--workers", opt->workers, "Threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--overwrite", opt->overwrite, "Replace the files an earlier export left in --out (default: refuse)");
  cmd->add_flag("--quiet", opt->quiet, "No progress on stderr");
  cmd->add_flag("--json", opt->json, "Print the summary as JSON on stdout");
  cmd->callback([opt] {
    if (!(opt->tolerance >= 0)) throw std::invalid_argument("--tolerance must be 0 or more pixels");
    if (opt->workers < 0) throw std::invalid_argument("--workers must be 0 (all cores) or more");
    if (opt->source != "hand" && opt->autoDir.empty()) {
      const std::filesystem::path workbenchAuto = std::filesystem::path(opt->drive) / "auto";
      if (!std::filesystem::is_directory(workbenchAuto / "regions"))
        throw std::invalid_argument("--source " + opt->source + " needs --auto DIR (the drive has no auto/ from Annotate Drive)");
      opt->autoDir = workbenchAuto.string();
    }
    refuseOutputsInDrives({opt->out}, {opt->drive});
    LabelExportParams p;
    p.drive = opt->drive;
    p.autoDir = opt->autoDir;
    p.source = opt->source == "hand" ? LabelSource::Hand : opt->source == "auto" ? LabelSource::Auto : LabelSource::Both;
    p.format = labelFormatFromName(opt->format);
    p.out = opt->out;
    p.tolerance = opt->tolerance;
    p.overwrite = opt->overwrite;
    p.workers = opt->workers;
    const CommandProgress progress(CommandProgress::styleFor(false, opt->quiet));  // stdout holds the summary
    const JobControl job = progress.stage("export");
    const LabelExportResult r = exportLabels(p, job);
    const double fps = r.seconds > 0 ? static_cast<double>(r.frames) / r.seconds : 0.0;
    if (opt->json) {
      std::cout << nlohmann::json{{"format", opt->format}, {"source", opt->source}, {"frames", r.frames},
                                  {"files", r.files.size()}, {"seconds", r.seconds}, {"frames_per_second", fps}}
                       .dump()
                << "\n";
      return;
    }
    std::cout << "exported " << r.frames << " masks as " << opt->format << " into " << opt->out << " (" << r.files.size()
              << " files, " << static_cast<long long>(fps) << " frames/s)\n";
  });
}

}  // namespace digihead::cli
