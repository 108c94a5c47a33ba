#include "drive/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>
#include <string>

#include "common/error.h"

namespace digihead {
namespace {

std::atomic<long long> g_faultAfterBytes{-1};

std::string temporaryName(const std::filesystem::path& path) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  return "." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rng() % 1000000007ULL);
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
  throw OutputError(path.string(), what + (err ? std::string(": ") + std::strerror(err) : std::string()));
}

}  // namespace

void setAtomicWriteFaultAfterBytes(long long bytes) { g_faultAfterBytes = bytes; }

void writeFileAtomically(const std::filesystem::path& path, std::span<const unsigned char> bytes,
                         WriteDurability durability) {
  const bool durable = durability == WriteDurability::Durable;
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const std::filesystem::path tmp = dir / temporaryName(path);

  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create a temporary file in " + dir.string(), errno);

  auto abandon = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what, err);
  };

  const long long limit = g_faultAfterBytes.load();
  std::size_t written = 0;
  while (written < bytes.size()) {
    std::size_t chunk = bytes.size() - written;
    if (limit >= 0) {
      if (static_cast<long long>(written) >= limit) abandon("write failed", ENOSPC);
      chunk = std::min<std::size_t>(chunk, static_cast<std::size_t>(limit - static_cast<long long>(written)));
    }
    const ssize_t n = ::write(fd, bytes.data() + written, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write failed", errno);
    }
    written += static_cast<std::size_t>(n);
  }
  if (durable && ::fsync(fd) != 0) abandon("fsync failed", errno);
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    fail(path, "close failed", errno);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "rename failed", err);
  }
  if (!durable) return;
  // Make the rename itself durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view text, WriteDurability durability) {
  writeFileAtomically(path, std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(text.data()), text.size()),
                      durability);
}

void syncOutputs(const std::filesystem::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(folder, "cannot open the folder to flush it", errno);
  const int rc = ::syncfs(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) fail(folder, "flushing the written files failed", err);
}

}  // namespace digihead
