#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace digihead {

/// Refuses an output path that is, or lies inside, a drive's hand
/// annotations (`annotations/`) or ground truth (`truth/`): something
/// computed must never land where a person painted or where the exact
/// answers are (docs/formats.md, "Outputs").
///
/// Checked against each of `drives` (the drive folders the command reads,
/// whether or not their annotations/ exists yet; an empty path, a drive
/// option left unset, is skipped), and against any drive that
/// `out` lies in (an `annotations` or `truth` folder beside a drive.json).
/// Paths are resolved with weakly_canonical, so `.`, `..` and symlinks are
/// seen through.
/// @throws InputError naming `out` and the drive folder
void checkOutputOutsideDrives(const std::filesystem::path& out, const std::vector<std::filesystem::path>& drives);

/// Refuses to replace files that already exist: a command that writes into an
/// existing folder replaces only what the user allows (`overwriteOption`).
/// @param files the files the command is about to write
/// @param overwriteOption the option that allows it, named in the message (e.g. "--overwrite")
/// @throws InputError naming the first existing file and how many more there are
void checkNoFileToReplace(const std::vector<std::filesystem::path>& files, std::string_view overwriteOption);

}  // namespace digihead
