#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace digihead::cli {

/// Every command that writes calls this before any work: each non-empty path
/// of `outputs` (an output option left unset is empty) must lie outside the
/// annotations/ and truth/ of the drives the command reads (`drives`; empty
/// ones, drive options left unset, are skipped) and of any drive it
/// lies in. See checkOutputOutsideDrives (drive/output_guard.h).
/// @throws InputError naming the output and the drive
void refuseOutputsInDrives(const std::vector<std::string>& outputs, const std::vector<std::string>& drives);

/// The files a drive annotation run (annotateDrive()) writes into `out` for
/// `frames`: regions/, confidence/ and overlay/ as asked, and `summaryName`
/// (none when empty), for checkNoFileToReplace before any work.
std::vector<std::filesystem::path> annotateOutputFiles(const std::filesystem::path& out, const std::vector<int>& frames,
                                                       bool confidence, bool overlay, const std::string& summaryName);

}  // namespace digihead::cli
