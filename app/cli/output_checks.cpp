#include "output_checks.h"

#include <filesystem>

#include "drive/output_guard.h"

namespace digihead::cli {

void refuseOutputsInDrives(const std::vector<std::string>& outputs, const std::vector<std::string>& drives) {
  const std::vector<std::filesystem::path> dirs(drives.begin(), drives.end());
  for (const std::string& out : outputs)
    if (!out.empty()) checkOutputOutsideDrives(out, dirs);
}

}  // namespace digihead::cli
