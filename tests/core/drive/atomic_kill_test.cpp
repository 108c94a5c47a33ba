// Kills a writer process at random points during atomic saves and checks that
// the file is always whole: the old version or the new one, never a mix.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>
#include <string>

#include "drive/atomic_file.h"
#include "test_support.h"

using namespace digihead;

namespace {
constexpr std::size_t kSize = 64 * 1024;

std::string version(int k) { return std::string(kSize, static_cast<char>('a' + k % 26)); }

bool whole(const std::string& s) {
  return s.size() == kSize && s.find_first_not_of(s[0]) == std::string::npos && s[0] >= 'a' && s[0] <= 'z';
}
}  // namespace

TEST(AtomicFileKill, KilledWriterNeverLeavesAPartialFile) {
  digihead::test::TempDir tmp;
  const auto path = tmp / "mask.png";
  writeFileAtomically(path, version(0));
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delayUs(0, 12000);
  int trials = 0, lost = 0, changed = 0;
  for (; trials < 200; ++trials) {
    const std::string before = digihead::test::readText(path);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int k = 1;; ++k) writeFileAtomically(path, version(before[0] - 'a' + k));
    }
    ::usleep(static_cast<useconds_t>(delayUs(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::string now = digihead::test::readText(path);
    if (!whole(now)) ++lost;
    else if (now != before) ++changed;
  }
  EXPECT_EQ(lost, 0) << "of " << trials << " kills";
  // The writer must really have been interrupted mid-way often enough to mean something.
  EXPECT_GT(changed, 10);
}
