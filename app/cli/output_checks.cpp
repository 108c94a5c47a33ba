#include "output_checks.h"

#include <filesystem>

#include "drive/frame_file_name.h"
#include "drive/output_guard.h"

namespace digihead::cli {

void refuseOutputsInDrives(const std::vector<std::string>& outputs, const std::vector<std::string>& drives) {
  const std::vector<std::filesystem::path> dirs(drives.begin(), drives.end());
  for (const std::string& out : outputs)
    if (!out.empty()) checkOutputOutsideDrives(out, dirs);
}

std::vector<std::filesystem::path> annotateOutputFiles(const std::filesystem::path& out, const std::vector<int>& frames,
                                                       bool confidence, bool overlay, const std::string& summaryName) {
  std::vector<std::filesystem::path> files;
  for (int f : frames) {
    files.push_back(out / "regions" / frameFileName(f, "png"));
    if (confidence) files.push_back(out / "confidence" / frameFileName(f, "png"));
    if (overlay) files.push_back(out / "overlay" / frameFileName(f, "jpg"));
  }
  if (!summaryName.empty()) files.push_back(out / summaryName);
  return files;
}

}  // namespace digihead::cli
