#include "record/csv_appender.h"

#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include "common/error.h"

namespace digihead {

CsvAppender::CsvAppender(const std::filesystem::path& path, std::string_view header, std::chrono::milliseconds syncInterval)
    : m_path(path), m_syncInterval(syncInterval) {
  m_fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (m_fd < 0) throw OutputError(path.string(), std::string("cannot create: ") + std::strerror(errno));
  m_lastSync = std::chrono::steady_clock::now();
  appendRow(header);
  sync();
}

CsvAppender::~CsvAppender() {
  if (m_fd >= 0) {
    ::fdatasync(m_fd);
    ::close(m_fd);
  }
}

void CsvAppender::writeAll(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(m_fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(m_path.string(), std::string("cannot append: ") + std::strerror(errno));
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void CsvAppender::appendRow(std::string_view row) {
  std::string line;
  line.reserve(row.size() + 1);
  line.append(row);
  line.push_back('\n');
  writeAll(line);
  const auto now = std::chrono::steady_clock::now();
  if (now - m_lastSync >= m_syncInterval) {
    sync();
    m_lastSync = now;
  }
}

void CsvAppender::sync() {
  if (::fdatasync(m_fd) != 0) throw OutputError(m_path.string(), std::string("cannot sync: ") + std::strerror(errno));
}

}  // namespace digihead
