#include "drive/output_guard.h"

#include <array>
#include <string>

#include "common/error.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {

struct ProtectedFolder {
  const char* name;
  const char* what;
};
constexpr std::array<ProtectedFolder, 2> kProtected{{{"annotations", "hand annotations"}, {"truth", "ground truth"}}};

// Absolute, with `.`, `..` and the symlinks of its existing part resolved, and
// no trailing separator (so "a/annotations/" and "a/annotations" compare equal).
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) r = fs::absolute(p).lexically_normal();
  if (!r.has_filename() && r.has_relative_path()) r = r.parent_path();
  return r;
}

bool isSameOrInside(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p)
    if (p == path.end() || *p != *f) return false;
  return true;
}

[[noreturn]] void refuse(const fs::path& out, const ProtectedFolder& kind, const fs::path& drive, const fs::path& folder) {
  throw InputError(out.string(), "",
                   std::string("is inside the ") + kind.what + " of drive " + drive.string() + " (" + folder.string() +
                       "): computed output never goes there; choose an output outside the drive's annotations/ and truth/");
}

void checkAgainstDrive(const fs::path& out, const fs::path& resolvedOut, const fs::path& drive) {
  for (const ProtectedFolder& kind : kProtected) {
    const fs::path folder = resolved(drive / kind.name);
    if (isSameOrInside(resolvedOut, folder)) refuse(out, kind, drive, folder);
  }
}

// A drive the command was not told about: `out` lies in an annotations/ or
// truth/ folder that has a drive.json beside it.
void checkEnclosingDrives(const fs::path& out, const fs::path& resolvedOut) {
  for (fs::path a = resolvedOut; a.has_relative_path(); a = a.parent_path()) {
    for (const ProtectedFolder& kind : kProtected) {
      std::error_code ec;
      if (a.filename() == kind.name && fs::exists(a.parent_path() / "drive.json", ec)) refuse(out, kind, a.parent_path(), a);
    }
  }
}

}  // namespace

void checkOutputOutsideDrives(const fs::path& out, const std::vector<fs::path>& drives) {
  const fs::path r = resolved(out);
  for (const fs::path& d : drives)
    if (!d.empty()) checkAgainstDrive(out, r, d);
  checkEnclosingDrives(out, r);
}

void checkNoFileToReplace(const std::vector<fs::path>& files, std::string_view overwriteOption) {
  const fs::path* first = nullptr;
  std::size_t existing = 0;
  for (const fs::path& f : files) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(f, ec))) continue;
    if (!first) first = &f;
    ++existing;
  }
  if (!first) return;
  std::string what = "already exists";
  if (existing > 1) what += " (and " + std::to_string(existing - 1) + " more of the files this command would write)";
  what += ": a command replaces no file it did not write in this run; give " + std::string(overwriteOption) +
          " to replace them, or choose another output folder";
  throw InputError(first->string(), "", what);
}

}  // namespace digihead
