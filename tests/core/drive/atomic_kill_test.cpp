// Kills a writer process at random points during atomic saves and checks that
// the file is always whole: the old version or a newer one, never a mix, never
// missing. Trials: 300 without fsync and 30 with it by default;
// DIGIHEAD_KILL_TRIALS / DIGIHEAD_KILL_TRIALS_DURABLE set more (docs/reliability.md).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "drive/atomic_file.h"
#include "test_support.h"

using namespace digihead;

namespace {
// Small files of a size that depends on the version, so a mix of two
// versions shows in the size as well as in the bytes.
std::size_t sizeOf(char c) { return 1024 + static_cast<std::size_t>(c - 'a') % 7 * 512; }
std::string version(int k) {
  const char c = static_cast<char>('a' + k % 26);
  return std::string(sizeOf(c), c);
}

bool whole(const std::string& s) {
  return !s.empty() && s[0] >= 'a' && s[0] <= 'z' && s.size() == sizeOf(s[0]) && s.find_first_not_of(s[0]) == std::string::npos;
}

int trialCount(const char* env, int fallback) {
  const char* v = std::getenv(env);
  const int n = v ? std::atoi(v) : 0;
  return n > 0 ? n : fallback;
}

struct KillFigures {
  int trials = 0, lost = 0, changed = 0;
  std::size_t temporaries = 0;
  long long saveUs = 0;
};

// Forks a writer that saves `path` over and over with `durability` and kills
// it after a random delay spread over about 1.5 saves (4 durable ones), `trials` times.
KillFigures killWriters(const std::filesystem::path& path, WriteDurability durability, int trials, unsigned seed) {
  KillFigures k;
  k.trials = trials;
  // How long one save takes here, to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  for (int v = 0; v < 4; ++v) writeFileAtomically(path, version(v), durability);
  k.saveUs = std::max<long long>(
      20, std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count() / 4);
  std::mt19937 rng(seed);
  // A durable save in the child is slower than the parent's timing shows
  // (its first fsync flushes more), so its kills are spread wider.
  const long long spreadUs = durability == WriteDurability::Durable ? k.saveUs * 4 : k.saveUs * 3 / 2;
  std::uniform_int_distribution<long long> delayUs(0, spreadUs);
  for (int t = 0; t < trials; ++t) {
    const std::string before = digihead::test::readText(path);
    // The child says when it starts saving, so the random delay is spread over
    // its saves and not spent in fork (which on a loaded machine can take
    // longer than a save).
    int ready[2];
    if (::pipe(ready) != 0) {
      ADD_FAILURE() << "pipe failed";
      return k;
    }
    const pid_t child = ::fork();
    if (child < 0) {
      ADD_FAILURE() << "fork failed";
      return k;
    }
    if (child == 0) {
      ::close(ready[0]);
      if (::write(ready[1], "r", 1) != 1) ::_exit(2);
      for (int v = 1;; ++v) writeFileAtomically(path, version(before[0] - 'a' + v), durability);
    }
    ::close(ready[1]);
    char c = 0;
    if (::read(ready[0], &c, 1) != 1) ADD_FAILURE() << "the writer did not start";
    ::close(ready[0]);
    ::usleep(static_cast<useconds_t>(delayUs(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::string now = digihead::test::readText(path);
    if (!whole(now)) ++k.lost;
    else if (now != before) ++k.changed;
  }
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path()))
    if (e.path().filename() != path.filename()) ++k.temporaries;  // killed writers' dot-files, never the final name
  return k;
}

// The figures on stdout and, trials and losses, in the test's XML report.
void report(const char* what, const KillFigures& k) {
  std::printf("[kill test, %s] %d trials, %d files lost, %d saw a new version, %zu temporaries left, save %lld us\n", what,
              k.trials, k.lost, k.changed, k.temporaries, k.saveUs);
  ::testing::Test::RecordProperty("trials", k.trials);
  ::testing::Test::RecordProperty("lost", k.lost);
}
}  // namespace

// Without fsync a save is fast, so hundreds of kills fit in a second; the
// atomicity against a killed process (temporary + rename) is the same code.
TEST(AtomicFileKill, KilledWriterNeverLeavesAPartialFile) {
  digihead::test::TempDir tmp;
  const KillFigures k = killWriters(tmp / "mask.png", WriteDurability::Deferred, trialCount("DIGIHEAD_KILL_TRIALS", 300), 12345);
  report("no fsync", k);
  EXPECT_EQ(k.lost, 0) << "of " << k.trials << " kills";
  // Some kills landed after a save completed and some before: the kills
  // really spread over the writes (exact shares depend on the machine's load).
  EXPECT_GT(k.changed, 0);
  EXPECT_LT(k.changed, k.trials);
}

// The durable path (fsync of file and folder) too; fewer trials, as each
// save takes milliseconds of fsync.
TEST(AtomicFileKill, KilledDurableWriterNeverLeavesAPartialFile) {
  digihead::test::TempDir tmp;
  const KillFigures k =
      killWriters(tmp / "drive.json", WriteDurability::Durable, trialCount("DIGIHEAD_KILL_TRIALS_DURABLE", 30), 777);
  report("fsync", k);
  EXPECT_EQ(k.lost, 0) << "of " << k.trials << " kills";
  EXPECT_GT(k.changed, 0);
}
