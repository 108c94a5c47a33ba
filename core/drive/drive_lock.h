#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace digihead {

/// Who holds (or held) a drive's lock, as written in its lock file.
struct DriveLockOwner {
  long long pid = 0;
  std::string host;     ///< gethostname() of the holder
  std::string time;     ///< when it was taken, ISO 8601 UTC ("2026-12-14T23:59:01Z")
  std::string program;  ///< what took it, e.g. "digihead 0.1.0"

  /// "pid 4242 on host 'lab-3' since 2026-12-14T23:59:01Z (digihead)"
  std::string describe() const;
};

/// An advisory lock on a drive folder, so two workbenches do not edit the same
/// annotations: the file `drive.lock` in the drive folder (JSON, format
/// "digihead-drive-lock", see docs/formats.md) holding pid, host and time.
///
/// The file appears whole or not at all: it is written to a temporary name and
/// hard-linked into place, which fails if a lock already exists. A lock whose
/// holder is on this host and whose pid no longer runs (a crashed workbench)
/// is stale and is taken over; so is a lock file that cannot be parsed. A lock
/// of another host cannot be checked and counts as held (the user may
/// override with `force`). Two processes taking over the same stale lock in
/// the same instant may both succeed; that is the accepted limit of a
/// pid-based lock.
class DriveLock {
 public:
  static constexpr const char* kFileName = "drive.lock";
  static constexpr const char* kFormatName = "digihead-drive-lock";
  static constexpr int kFormatVersion = 1;

  /// Tries to lock `driveDir`. Never throws for a lock held by someone else:
  /// check held() and, if false, holder().
  /// @param force take the lock even if a live holder has it (the user overrode)
  /// @throws OutputError if the lock file cannot be written (read-only folder:
  ///         the caller opens read-only)
  static DriveLock acquire(const std::filesystem::path& driveDir, const std::string& program = "digihead",
                           bool force = false);

  /// The owner recorded in `driveDir`'s lock file, if there is a readable one.
  static std::optional<DriveLockOwner> readOwner(const std::filesystem::path& driveDir);
  /// Whether `owner` is known to be dead: same host and no process has its pid.
  static bool isStale(const DriveLockOwner& owner);

  DriveLock(DriveLock&& other) noexcept;
  DriveLock& operator=(DriveLock&& other) noexcept;
  DriveLock(const DriveLock&) = delete;
  DriveLock& operator=(const DriveLock&) = delete;
  ~DriveLock();

  /// Whether this object holds the lock (and will remove the file on release).
  bool held() const { return m_held; }
  /// Who holds the lock when held() is false; the previous (stale or
  /// overridden) holder when held() is true and one was replaced.
  const std::optional<DriveLockOwner>& holder() const { return m_holder; }
  /// True if a stale lock was replaced (the previous workbench crashed).
  bool replacedStale() const { return m_replacedStale; }
  /// Removes the lock file if this object holds it (only if it is still ours).
  void release();

  std::filesystem::path path() const { return m_dir / kFileName; }

 private:
  DriveLock() = default;
  std::filesystem::path m_dir;
  DriveLockOwner m_self;
  bool m_held = false;
  bool m_replacedStale = false;
  std::optional<DriveLockOwner> m_holder;
};

}  // namespace digihead
