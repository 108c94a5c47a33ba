#include "interop/image_folder_import.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <vector>

#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "interop/label_import.h"

namespace digihead {

namespace fs = std::filesystem;

ImageFolderImportResult importImageFolder(const ImageFolderImportParams& p, const JobControl& job) {
  if (!fs::is_directory(p.images)) throw InputError(p.images.string(), "", "is not a folder");
  if (!(p.fps > 0 && p.fps <= 1000)) throw std::invalid_argument("--fps must be in (0, 1000]");
  std::vector<std::string> names;
  std::string extension;
  for (const auto& e : fs::directory_iterator(p.images)) {
    if (!e.is_regular_file() || e.path().filename().string()[0] == '.') continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".jpeg") ext = ".jpg";
    if (ext != ".jpg" && ext != ".png") continue;
    if (extension.empty()) extension = ext;
    if (ext != extension)
      throw InputError(e.path().string(), "", "is " + ext + " but other images are " + extension +
                                                  ": a drive's frames share one extension (convert them first)");
    names.push_back(e.path().filename().string());
  }
  if (names.empty()) throw InputError(p.images.string(), "", "holds no .jpg, .jpeg or .png images");
  std::sort(names.begin(), names.end(), naturalLess);

  if (fs::exists(p.out) && !fs::is_empty(p.out)) throw OutputError(p.out.string(), "already holds files (give a new or empty folder)");
  std::error_code ec;
  fs::create_directories(p.out / "frames", ec);
  if (ec) throw OutputError((p.out / "frames").string(), "cannot create the folder: " + ec.message());
  std::string csv = "source,frame\n";
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (job.stopRequested()) throw JobCancelled{};
    if (names[k].find_first_of(",\"\n\r") != std::string::npos)
      throw InputError((p.images / names[k]).string(), "", "a name with a comma, quote or line break cannot go into frame_names.csv");
    const fs::path from = p.images / names[k];
    const fs::path to = p.out / "frames" / frameFileName(static_cast<int>(k), extension.substr(1));
    fs::create_hard_link(from, to, ec);
    if (ec) {
      ec.clear();
      fs::copy_file(from, to, ec);
      if (ec) throw OutputError(to.string(), "cannot copy " + from.string() + ": " + ec.message());
    }
    csv += names[k] + "," + std::to_string(k) + "\n";
    job.report(k + 1, names.size());
  }
  ImageFolderImportResult r;
  r.frames = names.size();
  r.namesCsv = p.out / "frame_names.csv";
  writeFileAtomically(r.namesCsv, csv);
  Drive drive = Drive::create(p.out, p.name.empty() ? fs::absolute(p.out).filename().string() : p.name, p.fps);
  drive.setFramesPattern("frames/%06d" + extension);
  drive.extra()["imported_from"] = fs::absolute(p.images).lexically_normal().string();
  drive.save();
  return r;
}

}  // namespace digihead
