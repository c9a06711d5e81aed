// write_file_atomically: the new contents or the old, never a part, and no temporary left.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cell/core/atomic_file.hpp"

namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cell-atomic-XXXXXX";
    dir_ = mkdtemp(tmpl);
  }
  void TearDown() override { fs::remove_all(dir_); }
  size_t entries() const { return size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator())); }
  fs::path dir_;
};

TEST_F(AtomicFile, ReplacesTheContentsAndSetsTheModeLeavingNoTemporary) {
  const fs::path f = dir_ / "cell.yaml";
  std::ofstream(f) << "old contents, longer than the new";
  cell::write_file_atomically(f.string(), "new", 0640);
  EXPECT_EQ(read(f), "new");
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFile, CreatesAFileThatDidNotExist) {
  const fs::path f = dir_ / "reference.txt";
  cell::write_file_atomically(f.string(), std::string(100000, 'x'), 0644);
  EXPECT_EQ(read(f).size(), 100000u);
}

TEST_F(AtomicFile, ADirectoryItCannotWriteInIsAnErrorNamingThePathAndTheOldFileStays) {
  if (::geteuid() == 0) {
    // root writes anywhere: a missing directory instead
    const fs::path f = dir_ / "no" / "such" / "file";
    try {
      cell::write_file_atomically(f.string(), "x", 0644);
      FAIL() << "no error";
    } catch (const cell::AtomicWriteError& e) {
      EXPECT_NE(std::string(e.what()).find(f.string() + ": cannot create a temporary file"), std::string::npos)
          << e.what();
    }
    return;
  }
  const fs::path f = dir_ / "cell.yaml";
  std::ofstream(f) << "old";
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(cell::write_file_atomically(f.string(), "new", 0644), cell::AtomicWriteError);
  fs::permissions(dir_, fs::perms::owner_all);
  EXPECT_EQ(read(f), "old");
}

}  // namespace
