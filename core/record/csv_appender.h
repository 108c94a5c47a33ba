#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>

namespace digihead {

/// A CSV file that grows while a recording runs, so a recorder that is killed
/// leaves every row it had written. Each row goes to the kernel in a single
/// write() on an O_APPEND descriptor: a killed process never leaves half a
/// row, and rows survive the process (not a power cut: the data is fsync'ed
/// at most `syncInterval` apart, and on close).
///
/// This is the one writer that cannot be atomic by design (the whole point is
/// to keep what was written); every other file goes through writeFileAtomically.
class CsvAppender {
 public:
  /// Creates (truncates) `path` and writes `header` (without line end).
  /// @throws OutputError naming the path
  CsvAppender(const std::filesystem::path& path, std::string_view header,
              std::chrono::milliseconds syncInterval = std::chrono::milliseconds(1000));
  ~CsvAppender();
  CsvAppender(const CsvAppender&) = delete;
  CsvAppender& operator=(const CsvAppender&) = delete;

  /// Appends one row (without line end). @throws OutputError (disk full, …)
  void appendRow(std::string_view row);
  /// fsyncs what was written so far.
  void sync();
  const std::filesystem::path& path() const { return m_path; }

 private:
  void writeAll(std::string_view bytes);
  std::filesystem::path m_path;
  int m_fd = -1;
  std::chrono::milliseconds m_syncInterval;
  std::chrono::steady_clock::time_point m_lastSync;
};

}  // namespace digihead
