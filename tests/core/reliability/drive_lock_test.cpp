#include "drive/drive_lock.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::readText;
using digihead::test::TempDir;
using digihead::test::writeText;
namespace fs = std::filesystem;

namespace {
std::string thisHost() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// The pid of a process that has certainly exited (a reaped child).
long long deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

void writeLock(const fs::path& dir, long long pid, const std::string& host) {
  writeText(dir / DriveLock::kFileName, nlohmann::json{{"format", DriveLock::kFormatName},
                                                       {"version", 1},
                                                       {"pid", pid},
                                                       {"host", host},
                                                       {"time", "2026-12-14T20:00:00Z"},
                                                       {"program", "digihead"}}
                                            .dump());
}
}  // namespace

TEST(DriveLock, TakesWritesAndReleasesTheLockFile) {
  TempDir tmp;
  {
    DriveLock lock = DriveLock::acquire(tmp.path(), "digihead test");
    ASSERT_TRUE(lock.held());
    EXPECT_FALSE(lock.replacedStale());
    EXPECT_FALSE(lock.holder().has_value());
    const auto owner = DriveLock::readOwner(tmp.path());
    ASSERT_TRUE(owner.has_value());
    EXPECT_EQ(owner->pid, ::getpid());
    EXPECT_EQ(owner->host, thisHost());
    EXPECT_EQ(owner->program, "digihead test");
    EXPECT_EQ(owner->time.size(), 20u);  // 2026-12-14T23:59:01Z
    EXPECT_EQ(owner->time.back(), 'Z');
    const auto j = nlohmann::json::parse(readText(tmp / "drive.lock"));
    EXPECT_EQ(j["format"], "digihead-drive-lock");
    EXPECT_EQ(j["version"], 1);
    // No temporary is left beside it.
    EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1);
  }
  EXPECT_FALSE(fs::exists(tmp / "drive.lock"));
}

TEST(DriveLock, SecondOpenerIsToldWhoHoldsItAndCanOverride) {
  TempDir tmp;
  DriveLock first = DriveLock::acquire(tmp.path());
  ASSERT_TRUE(first.held());
  // Another process (a child) trying the same drive is refused and told who has it.
  const pid_t child = ::fork();
  if (child == 0) {
    DriveLock second = DriveLock::acquire(tmp.path());
    const bool ok = !second.held() && second.holder() && second.holder()->pid == ::getppid() && !second.replacedStale();
    ::_exit(ok ? 0 : 1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // The same process twice (two windows on one drive) is refused as well.
  DriveLock again = DriveLock::acquire(tmp.path());
  EXPECT_FALSE(again.held());
  ASSERT_TRUE(again.holder().has_value());
  EXPECT_EQ(again.holder()->describe().substr(0, 4), "pid ");
  again.release();  // not held: must not remove the other's lock
  EXPECT_TRUE(fs::exists(tmp / "drive.lock"));
  // The user overrides: the lock is taken; the first holder's release then leaves it alone.
  DriveLock forced = DriveLock::acquire(tmp.path(), "override", /*force=*/true);
  EXPECT_TRUE(forced.held());
  EXPECT_FALSE(forced.replacedStale());
  first.release();
  ASSERT_TRUE(DriveLock::readOwner(tmp.path()).has_value());
  EXPECT_EQ(DriveLock::readOwner(tmp.path())->program, "override");
}

TEST(DriveLock, StaleLockOfADeadProcessIsTakenOver) {
  TempDir tmp;
  const long long dead = deadPid();
  writeLock(tmp.path(), dead, thisHost());
  EXPECT_TRUE(DriveLock::isStale(*DriveLock::readOwner(tmp.path())));
  DriveLock lock = DriveLock::acquire(tmp.path());
  EXPECT_TRUE(lock.held());
  EXPECT_TRUE(lock.replacedStale());
  ASSERT_TRUE(lock.holder().has_value());
  EXPECT_EQ(lock.holder()->pid, dead);
  EXPECT_EQ(DriveLock::readOwner(tmp.path())->pid, ::getpid());
}

TEST(DriveLock, AHolderThatExitedButIsNotYetReapedIsStale) {
  TempDir tmp;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  // Wait for it to exit without reaping it: a zombie still answers kill(pid, 0).
  siginfo_t info{};
  ASSERT_EQ(::waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOWAIT), 0);
  ASSERT_EQ(::kill(child, 0), 0);
  writeLock(tmp.path(), child, thisHost());
  EXPECT_TRUE(DriveLock::isStale(*DriveLock::readOwner(tmp.path())));
  writeLock(tmp.path(), ::getpid(), thisHost());
  EXPECT_FALSE(DriveLock::isStale(*DriveLock::readOwner(tmp.path())));  // running
  int status = 0;
  ::waitpid(child, &status, 0);
}

TEST(DriveLock, KilledHolderLeavesAStaleLockThatIsTakenOver) {
  TempDir tmp;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    DriveLock lock = DriveLock::acquire(tmp.path());
    const char c = lock.held() ? 'y' : 'n';
    (void)!::write(ready[1], &c, 1);
    for (;;) ::pause();
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_EQ(c, 'y');
  EXPECT_FALSE(DriveLock::acquire(tmp.path()).held());  // alive: refused
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  DriveLock lock = DriveLock::acquire(tmp.path());
  EXPECT_TRUE(lock.held());
  EXPECT_TRUE(lock.replacedStale());
  EXPECT_EQ(lock.holder()->pid, child);
}

TEST(DriveLock, OtherHostCountsAsHeldAndBrokenFilesAsStale) {
  TempDir tmp;
  writeLock(tmp.path(), 1, "some-other-host.example");
  EXPECT_FALSE(DriveLock::isStale(*DriveLock::readOwner(tmp.path())));
  {
    DriveLock lock = DriveLock::acquire(tmp.path());
    EXPECT_FALSE(lock.held());
    EXPECT_EQ(lock.holder()->describe(), "pid 1 on host 'some-other-host.example' since 2026-12-14T20:00:00Z (digihead)");
  }
  EXPECT_TRUE(fs::exists(tmp / "drive.lock"));
  for (const std::string& broken : {std::string(), std::string("{\"format\":"), std::string("[1,2]"),
                                   std::string(R"({"format":"digihead-drive-lock","pid":"x","host":"h"})")}) {
    writeText(tmp / "drive.lock", broken);
    EXPECT_FALSE(DriveLock::readOwner(tmp.path()).has_value());
    DriveLock lock = DriveLock::acquire(tmp.path());
    EXPECT_TRUE(lock.held()) << broken;
    EXPECT_TRUE(lock.replacedStale()) << broken;
  }
}

TEST(DriveLock, UnwritableFolderIsAnOutputError) {
  TempDir tmp;
  writeText(tmp / "plain", "x");
  EXPECT_THROW(DriveLock::acquire(tmp / "plain"), OutputError);
}

TEST(DriveLock, ManyProcessesRacingForOneFreeLockOneWins) {
  // Pipes, not sleeps, order the race: every child is forked before any
  // tries, and the winner holds the lock until every child has tried (on a
  // loaded machine a late fork could otherwise find the lock released).
  TempDir tmp;
  constexpr int kChildren = 6;
  for (int round = 0; round < 4; ++round) {
    int go[2], tried[2], done[2];
    ASSERT_EQ(::pipe(go), 0);
    ASSERT_EQ(::pipe(tried), 0);
    ASSERT_EQ(::pipe(done), 0);
    std::vector<pid_t> children;
    for (int k = 0; k < kChildren; ++k) {
      const pid_t child = ::fork();
      if (child == 0) {
        ::close(go[1]);
        ::close(tried[0]);
        ::close(done[1]);
        char c = 0;
        if (::read(go[0], &c, 1) != 1) ::_exit(2);
        DriveLock lock = DriveLock::acquire(tmp.path());
        const bool held = lock.held();
        if (::write(tried[1], "t", 1) != 1) ::_exit(2);
        while (::read(done[0], &c, 1) > 0) {
        }  // until the parent closes it
        lock.release();  // _exit runs no destructors
        ::_exit(held ? 0 : 1);
      }
      children.push_back(child);
    }
    ::close(go[0]);
    ::close(tried[1]);
    ::close(done[0]);
    ASSERT_EQ(::write(go[1], std::string(kChildren, 'g').data(), kChildren), kChildren);
    for (int k = 0; k < kChildren; ++k) {
      char c = 0;
      ASSERT_EQ(::read(tried[0], &c, 1), 1);
    }
    ::close(done[1]);
    int winners = 0;
    for (pid_t c : children) {
      int status = 0;
      ::waitpid(c, &status, 0);
      winners += WIFEXITED(status) && WEXITSTATUS(status) == 0;
    }
    ::close(go[1]);
    ::close(tried[0]);
    EXPECT_EQ(winners, 1) << "round " << round;
    EXPECT_FALSE(fs::exists(tmp / "drive.lock"));
  }
}
