#include "vsonar/io/file_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>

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

TEST(ReadFileBytes, NamesTheFileThatCannotBeRead) {
  const Result<std::string> r = readFileBytes("/no/such/file");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().rfind("/no/such/file: ", 0), 0u);
  EXPECT_FALSE(readFileBytes("/tmp").ok());
}

}  // namespace
}  // namespace vsonar::io
