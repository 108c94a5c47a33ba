#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.h"
#include "drive/atomic_file.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::readText;
using digihead::test::TempDir;

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReplaces) {
  TempDir tmp;
  writeFileAtomically(tmp / "a.txt", "first");
  EXPECT_EQ(readText(tmp / "a.txt"), "first");
  writeFileAtomically(tmp / "a.txt", "second, longer");
  EXPECT_EQ(readText(tmp / "a.txt"), "second, longer");
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1);
}

TEST(AtomicFile, FullDiskLeavesOldFileWholeAndNoTemporary) {
  TempDir tmp;
  writeFileAtomically(tmp / "a.txt", "old contents");
  setAtomicWriteFaultAfterBytes(5);
  EXPECT_THROW(writeFileAtomically(tmp / "a.txt", std::string(1000, 'x')), OutputError);
  setAtomicWriteFaultAfterBytes(-1);
  EXPECT_EQ(readText(tmp / "a.txt"), "old contents");
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1);
}

TEST(AtomicFile, UnwritableDestinationNamesTheFile) {
  // A regular file where the folder should be: fails even for root, unlike permission bits.
  TempDir tmp;
  writeFileAtomically(tmp / "plain", "x");
  try {
    writeFileAtomically(tmp / "plain" / "a.txt", "x");
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_EQ(e.file(), (tmp / "plain" / "a.txt").string());
    EXPECT_NE(std::string(e.what()).find("cannot create a temporary file"), std::string::npos);
  }
}

TEST(AtomicFile, MissingFolderNamesTheFile) {
  TempDir tmp;
  try {
    writeFileAtomically(tmp / "no" / "such" / "a.txt", "x");
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_EQ(e.file(), (tmp / "no" / "such" / "a.txt").string());
  }
}
