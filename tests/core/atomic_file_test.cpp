// AtomicFile: the target appears whole on commit and is untouched before; failures and
// abandoned writes leave neither a half-written target nor a temporary behind.

#include "gale/core/atomic_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace gale {
namespace {

namespace fs = std::filesystem;

// A fresh empty directory for one test.
fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(GALE_BINARY_DIR) / ("atomic_file_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Names of the files in `dir`.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFile, CommitPutsTheWholeFileInPlaceAndLeavesNoTemporary) {
  const fs::path dir = freshDir("commit");
  const fs::path target = dir / "out.csv";
  {
    AtomicFile f(target.string());
    EXPECT_EQ(fs::path(f.tempPath()).parent_path(), dir);
    EXPECT_TRUE(isAtomicTemporary(fs::path(f.tempPath()).filename().string()));
    EXPECT_EQ(fs::path(f.tempPath()).extension(), ".csv");  // same ending as the target
    f.stream() << "a,b\n1,2\n";
    EXPECT_FALSE(fs::exists(target));  // nothing at the target before the commit
    f.commit();
    EXPECT_TRUE(f.committed());
  }
  EXPECT_EQ(slurp(target), "a,b\n1,2\n");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, ExistingTargetIsUntouchedUntilTheRename) {
  const fs::path dir = freshDir("replace");
  const fs::path target = dir / "out.txt";
  std::ofstream(target) << "old";
  AtomicFile f(target.string());
  f.stream() << "new content";
  f.stream().flush();
  EXPECT_EQ(slurp(target), "old");
  f.commit();
  EXPECT_EQ(slurp(target), "new content");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, AbandonedWriteKeepsTheOldFileAndRemovesTheTemporary) {
  const fs::path dir = freshDir("abandon");
  const fs::path target = dir / "out.txt";
  std::ofstream(target) << "old";
  {
    AtomicFile f(target.string());
    f.stream() << "half";
    ASSERT_TRUE(fs::exists(f.tempPath()));
  }  // destroyed without commit, as on an exception
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, FailingWriterPassesTheErrorOnAndLeavesNothing) {
  const fs::path dir = freshDir("writer");
  const fs::path target = dir / "picture.png";
  std::ofstream(target) << "old";
  EXPECT_THROW(writeFileAtomically(target.string(),
                                   [](const std::string& temp) {
                                     std::ofstream(temp) << "partial";
                                     throw std::runtime_error("renderer failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"picture.png"});
  // And the good path through the same helper.
  writeFileAtomically(target.string(), [](const std::string& temp) { std::ofstream(temp) << "png"; });
  EXPECT_EQ(slurp(target), "png");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"picture.png"});
}

TEST(AtomicFile, FailedRenameThrowsNamesTheTargetAndRemovesTheTemporary) {
  const fs::path dir = freshDir("rename");
  // A non-empty directory at the target: rename(2) cannot replace it.
  const fs::path target = dir / "taken";
  fs::create_directories(target / "inside");
  AtomicFile f(target.string());
  f.stream() << "data";
  try {
    f.commit();
    FAIL() << "renaming onto a non-empty directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(f.committed());
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  EXPECT_EQ(listing(dir), std::vector<std::string>{"taken"});
}

TEST(AtomicFile, MissingDirectoryFailsAtOnce) {
  const std::string target = (freshDir("missing") / "no" / "such" / "out.csv").string();
  try {
    AtomicFile f(target);
    FAIL() << "a temporary was created in a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, TemporariesOfOneTargetDoNotCollide) {
  const fs::path dir = freshDir("two");
  AtomicFile a((dir / "x").string());
  AtomicFile b((dir / "x").string());
  EXPECT_NE(a.tempPath(), b.tempPath());
  a.stream() << "a";
  b.stream() << "b";
  a.commit();
  b.commit();  // the later rename wins, whole
  EXPECT_EQ(slurp(dir / "x"), "b");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"x"});
}

}  // namespace
}  // namespace gale
