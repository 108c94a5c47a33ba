#pragma once

#include <filesystem>
#include <span>
#include <string_view>

namespace digihead {

/// How hard a write tries to survive a power cut.
enum class WriteDurability {
  /// fsync the file and its folder: for anything a person made or would have
  /// to redo (annotations, grids, models, drive.json).
  Durable,
  /// Temporary file + rename only, no fsync: still never a half-written file
  /// under the final name after a crash of the process, but a power cut may
  /// lose recent files. For bulk outputs that a command regenerates (masks of
  /// an auto-annotation, rendered frames), where two fsyncs per file would
  /// cap throughput; such jobs call syncOutputs() once at the end.
  Deferred,
};

/// Writes `bytes` to `path` atomically: the data goes to a temporary file in
/// the same folder, is fsync'ed, then renamed over `path` (and the folder is
/// fsync'ed). A crash or a failure at any point leaves either the old file or
/// the new one, never a mix; on failure the temporary is removed and an
/// OutputError naming `path` is thrown.
void writeFileAtomically(const std::filesystem::path& path, std::span<const unsigned char> bytes,
                         WriteDurability durability = WriteDurability::Durable);
void writeFileAtomically(const std::filesystem::path& path, std::string_view text,
                         WriteDurability durability = WriteDurability::Durable);

/// Flushes everything written on the file system holding `folder` (syncfs):
/// one call at the end of a job of Deferred writes makes them all durable.
/// @throws OutputError if the folder cannot be opened or the flush fails
void syncOutputs(const std::filesystem::path& folder);

/// Test hook: makes every atomic write fail after this many bytes (as a full
/// disk would); negative disables. Not thread-local: for single-threaded tests.
void setAtomicWriteFaultAfterBytes(long long bytes);

}  // namespace digihead
