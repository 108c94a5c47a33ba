#pragma once

#include <filesystem>
#include <mutex>
#include <span>
#include <string_view>
#include <vector>

namespace digihead {

/// The files of one export or import, written first under a hidden staging
/// folder inside `root` (`.digihead-staging-PID-N/`, same file system) and
/// moved to their final names under `root` only by commit(), once every one
/// is whole. A job that fails or is cancelled before commit() leaves nothing:
/// the destructor removes the staging folder.
///
/// Each staged file is itself written atomically (Deferred durability);
/// commit() renames each into place (replacing a file of that name, which
/// callers allow only when asked) and flushes the file system once.
class StagedOutput {
 public:
  /// @throws OutputError if `root` cannot be created
  explicit StagedOutput(std::filesystem::path root);
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  const std::filesystem::path& root() const { return m_root; }

  /// Stages `bytes` as `relative` (a path below root). Thread-safe.
  /// @throws OutputError naming the final path
  void write(const std::filesystem::path& relative, std::span<const unsigned char> bytes);
  void write(const std::filesystem::path& relative, std::string_view text);

  /// Where a file written by the caller itself (a stream) is staged; its
  /// folder exists. The file is moved by commit() like the others. Thread-safe.
  std::filesystem::path streamPath(const std::filesystem::path& relative);

  /// Moves every staged file into place, then removes the staging folder.
  /// @throws OutputError (files moved before the failure stay moved)
  void commit();

 private:
  std::filesystem::path prepare(const std::filesystem::path& relative);

  std::filesystem::path m_root;
  std::filesystem::path m_staging;
  std::mutex m_mutex;
  std::vector<std::filesystem::path> m_files;
};

}  // namespace digihead
