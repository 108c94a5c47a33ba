// digihead-cli import-labels: other tools' label masks as DigiHead region masks.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command_progress.h"
#include "commands.h"
#include "interop/label_import.h"

namespace digihead::cli {

void addImportLabelsCommand(CLI::App& app) {
  struct Options {
    std::string format, from, drive, out, map, names;
    int workers = 0;
    bool overwrite = false, quiet = false, json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "import-labels", "Import CamVid, Cityscapes, CVAT, Pascal VOC, COCO or labelme labels as a drive's region masks");
  cmd->add_option("DRIVE", opt->drive, "Drive the labels belong to: masks go into its annotations/regions/");
  cmd->add_option("--format", opt->format, "camvid, cityscapes, cvat, voc, coco or labelme")
      ->required()
      ->check(CLI::IsMember({"camvid", "cityscapes", "cvat", "voc", "coco", "labelme"}));
  cmd->add_option("--from", opt->from, "The labels: a folder (a COCO instances JSON file for coco)")->required();
  cmd->add_option("--out", opt->out, "Instead of DRIVE: write OUT/regions/ (no frame checks)");
  cmd->add_option("--map", opt->map, "Mapping file: 'class or id = safe | unsafe | unannotated' lines (default: road-scene rules)");
  cmd->add_option("--names", opt->names, "CSV source,frame: the frame of each label file (default: numeric names, else natural order)");
  cmd->add_option("--workers", opt->workers, "Threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--overwrite", opt->overwrite, "Replace masks that exist (default: refuse, hand-made masks are kept)");
  cmd->add_flag("--quiet", opt->quiet, "No progress on stderr");
  cmd->add_flag("--json", opt->json, "Print the summary as JSON on stdout");
  cmd->callback([opt] {
    if (opt->drive.empty() == opt->out.empty()) throw std::invalid_argument("give either DRIVE or --out DIR");
    if (opt->workers < 0) throw std::invalid_argument("--workers must be 0 (all cores) or more");
    LabelImportParams p;
    p.format = labelFormatFromName(opt->format);
    p.from = opt->from;
    p.drive = opt->drive;
    p.out = opt->out;
    p.mapping = opt->map;
    p.names = opt->names;
    p.overwrite = opt->overwrite;
    p.workers = opt->workers;
    const CommandProgress progress(CommandProgress::styleFor(false, opt->quiet));  // stdout holds the summary
    const JobControl job = progress.stage("import");
    const LabelImportResult r = importLabels(p, job);
    if (opt->json) {
      std::cout << nlohmann::json{{"format", opt->format},
                                  {"masks", r.masks},
                                  {"names", r.namesCsv.string()},
                                  {"pixels", {{"unannotated", r.pixels[0]}, {"safe", r.pixels[1]}, {"unsafe", r.pixels[2]}}},
                                  {"seconds", r.seconds}}
                       .dump()
                << "\n";
      return;
    }
    std::cout << "imported " << r.masks << " masks from " << opt->format << " (" << r.pixels[1] << " safe, " << r.pixels[2]
              << " unsafe, " << r.pixels[0] << " unannotated pixels); frame names in " << r.namesCsv.string() << "\n";
  });
}

}  // namespace digihead::cli
