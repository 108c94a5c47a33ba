#pragma once

#include <filesystem>
#include <span>
#include <string_view>

namespace digihead {

/// Writes `bytes` to `path` atomically: the data goes to a temporary file in
/// the same folder, is fsync'ed, then renamed over `path` (and the folder is
/// fsync'ed). A crash or a failure at any point leaves either the old file or
/// the new one, never a mix; on failure the temporary is removed and an
/// OutputError naming `path` is thrown.
void writeFileAtomically(const std::filesystem::path& path, std::span<const unsigned char> bytes);
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);

/// Test hook: makes every atomic write fail after this many bytes (as a full
/// disk would); negative disables. Not thread-local: for single-threaded tests.
void setAtomicWriteFaultAfterBytes(long long bytes);

}  // namespace digihead
