#include "vsonar/io/file_util.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <thread>

#include "test_paths.hpp"

namespace vsonar::io {
namespace {

using vsonar::testing::ScratchDir;

TEST(WriteFileAtomic, ReplacesWholeAndLeavesNoTemporaries) {
  ScratchDir dir;
  const std::string path = dir / "out.bin";
  ASSERT_TRUE(writeFileAtomic(path, "first").ok());
  ASSERT_TRUE(writeFileAtomic(path, std::string(100000, 'x')).ok());
  EXPECT_EQ(readFileBytes(path).value(), std::string(100000, 'x'));
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(WriteFileAtomic, FailsCleanlyWhenTheFolderIsMissingOrTheTargetIsAFolder) {
  ScratchDir dir;
  const Status missing = writeFileAtomic(dir / "no/such/out.bin", "x");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("does not exist"), std::string::npos) << missing.error();
  std::filesystem::create_directories(dir / "sub");
  EXPECT_FALSE(writeFileAtomic(dir / "sub", "x").ok());
  EXPECT_TRUE(std::filesystem::is_directory(dir / "sub"));
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1) << "a temporary file was left behind";
}

// Issue 15: a whole-file output through a symlink writes the link's target
// (the link stays); a FIFO or a device is streamed to, never replaced.
TEST(WriteFileAtomic, WritesThroughLinksAndStreamsToFifosAndDevices) {
  namespace fs = std::filesystem;
  ScratchDir dir;
  ASSERT_TRUE(writeFileAtomic(dir / "target.json", "old").ok());
  fs::create_symlink(dir / "target.json", dir / "link.json");
  ASSERT_TRUE(writeFileAtomic(dir / "link.json", "new").ok());
  EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
  EXPECT_EQ(readFileBytes(dir / "target.json").value(), "new");
  // A dangling link: the target is created.
  fs::create_symlink(dir / "later.json", dir / "dangling.json");
  ASSERT_TRUE(writeFileAtomic(dir / "dangling.json", "made").ok());
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.json"));
  EXPECT_EQ(readFileBytes(dir / "later.json").value(), "made");

  const std::string fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    const Result<std::string> r = readFileBytes(fifo);
    got = r.ok() ? *r : "read failed: " + r.error();
  });
  const Status s = writeFileAtomic(fifo, std::string(100000, 'f'));
  reader.join();
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(got, std::string(100000, 'f'));
  EXPECT_TRUE(fs::is_fifo(fifo));

  ASSERT_TRUE(writeFileAtomic("/dev/null", "nothing").ok());
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(ReadFileBytes, NamesTheFileThatCannotBeRead) {
  const Result<std::string> r = readFileBytes("/no/such/file");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().rfind("/no/such/file: ", 0), 0u);
  EXPECT_FALSE(readFileBytes("/tmp").ok());
}

}  // namespace
}  // namespace vsonar::io
