#include "drive/drive_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {

std::string hostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// Linux: state Z (zombie) or X (dead) in /proc/PID/stat. Elsewhere, or when
// it cannot be read, the process counts as running.
bool processHasExited(long long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const std::size_t comm = stat.rfind(')');  // the name may hold spaces and ')'
  if (comm == std::string::npos || comm + 2 >= stat.size()) return false;
  const char state = stat[comm + 2];
  return state == 'Z' || state == 'X';
}

std::string nowIso() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string lockText(const DriveLockOwner& o) {
  const nlohmann::json j = {{"format", DriveLock::kFormatName}, {"version", DriveLock::kFormatVersion},
                            {"pid", o.pid},  {"host", o.host},
                            {"time", o.time}, {"program", o.program}};
  return j.dump(2) + "\n";
}

bool sameOwner(const DriveLockOwner& a, const DriveLockOwner& b) {
  return a.pid == b.pid && a.host == b.host && a.time == b.time && a.program == b.program;
}

// Writes `text` to a fresh file; false with errno set on failure.
bool writeNew(const fs::path& p, const std::string& text) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(p.c_str());
      errno = err;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  return true;
}

enum class Create { Done, Exists, Failed };

// Creates the lock file whole or not at all: a complete temporary is
// hard-linked to the final name (link fails if the name exists). Where hard
// links are not supported, O_EXCL creation is the fallback.
Create createLock(const fs::path& lock, const std::string& text, int& err) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  const fs::path tmp = lock.parent_path() / (".drive.lock.tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rng() % 1000000007ULL));
  if (!writeNew(tmp, text)) {
    err = errno;
    return Create::Failed;
  }
  if (::link(tmp.c_str(), lock.c_str()) == 0) {
    ::unlink(tmp.c_str());
    return Create::Done;
  }
  const int linkErr = errno;
  ::unlink(tmp.c_str());
  if (linkErr == EEXIST) return Create::Exists;
  if (linkErr == EPERM || linkErr == ENOTSUP || linkErr == EOPNOTSUPP || linkErr == EMLINK) {
    if (writeNew(lock, text)) return Create::Done;
    if (errno == EEXIST) return Create::Exists;
  }
  err = linkErr;
  return Create::Failed;
}

}  // namespace

std::string DriveLockOwner::describe() const {
  std::string s = "pid " + std::to_string(pid) + " on host '" + host + "'";
  if (!time.empty()) s += " since " + time;
  if (!program.empty()) s += " (" + program + ")";
  return s;
}

std::optional<DriveLockOwner> DriveLock::readOwner(const fs::path& driveDir) {
  std::ifstream in(driveDir / kFileName, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("format", std::string()) != kFormatName) return std::nullopt;
  if (!j.contains("pid") || !j["pid"].is_number_integer() || !j.contains("host") || !j["host"].is_string()) return std::nullopt;
  DriveLockOwner o;
  o.pid = j["pid"].get<long long>();
  o.host = j["host"].get<std::string>();
  if (j.contains("time") && j["time"].is_string()) o.time = j["time"].get<std::string>();
  if (j.contains("program") && j["program"].is_string()) o.program = j["program"].get<std::string>();
  return o;
}

bool DriveLock::isStale(const DriveLockOwner& owner) {
  if (owner.host != hostName()) return false;  // cannot tell: assume alive
  if (owner.pid <= 0 || owner.pid > 0x7fffffff) return true;
  // Signal 0 only checks existence; EPERM means it exists under another user.
  if (::kill(static_cast<pid_t>(owner.pid), 0) != 0) return errno == ESRCH;
  // A holder that has exited but is not yet reaped (a zombie) still answers
  // signal 0, yet it will never release the lock.
  return processHasExited(owner.pid);
}

DriveLock DriveLock::acquire(const fs::path& driveDir, const std::string& program, bool force) {
  DriveLock lock;
  lock.m_dir = driveDir;
  lock.m_self = {static_cast<long long>(::getpid()), hostName(), nowIso(), program};
  const std::string text = lockText(lock.m_self);
  const fs::path file = lock.path();
  // A few rounds: a stale or overridden lock is removed and creation retried.
  for (int round = 0; round < 4; ++round) {
    int err = 0;
    const Create c = createLock(file, text, err);
    if (c == Create::Done) {
      lock.m_held = true;
      return lock;
    }
    if (c == Create::Failed) throw OutputError(file.string(), std::string("cannot create the lock file: ") + std::strerror(err));
    const std::optional<DriveLockOwner> owner = readOwner(driveDir);
    std::error_code ec;
    if (!owner) {
      // Unparseable (or removed meanwhile): not a lock anyone can be holding.
      if (fs::exists(file, ec)) lock.m_replacedStale = true;
      fs::remove(file, ec);
      continue;
    }
    const bool ownProcess = owner->pid == lock.m_self.pid && owner->host == lock.m_self.host;
    const bool stale = !ownProcess && isStale(*owner);
    lock.m_holder = owner;
    if (!stale && !force) return lock;
    lock.m_replacedStale = lock.m_replacedStale || stale;
    // Remove only the lock we inspected (not one taken meanwhile by another process).
    const std::optional<DriveLockOwner> again = readOwner(driveDir);
    if (again && sameOwner(*again, *owner)) fs::remove(file, ec);
  }
  return lock;
}

DriveLock::DriveLock(DriveLock&& o) noexcept
    : m_dir(std::move(o.m_dir)), m_self(std::move(o.m_self)), m_held(o.m_held), m_replacedStale(o.m_replacedStale),
      m_holder(std::move(o.m_holder)) {
  o.m_held = false;
}

DriveLock& DriveLock::operator=(DriveLock&& o) noexcept {
  if (this != &o) {
    release();
    m_dir = std::move(o.m_dir);
    m_self = std::move(o.m_self);
    m_held = o.m_held;
    m_replacedStale = o.m_replacedStale;
    m_holder = std::move(o.m_holder);
    o.m_held = false;
  }
  return *this;
}

DriveLock::~DriveLock() { release(); }

void DriveLock::release() {
  if (!m_held) return;
  m_held = false;
  const std::optional<DriveLockOwner> owner = readOwner(m_dir);
  std::error_code ec;
  if (owner && sameOwner(*owner, m_self)) fs::remove(path(), ec);
}

}  // namespace digihead
