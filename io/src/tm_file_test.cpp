#include "vsonar/io/tm_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "test_paths.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/image_io.hpp"

namespace vsonar::io {
namespace {

namespace fs = std::filesystem;
using vsonar::testing::dataDir;
using vsonar::testing::ScratchDir;

const std::string kPrimeHeader = "TMAP\nYUV'8\n16 64 64\n";
const std::string kSwappedHeader = "TMAP\nYUV8\n16 64 64\n";

std::string randomData(unsigned seed) {
  std::mt19937 rng(seed);
  std::string d(ColorTable::kSize, '\0');
  for (char& c : d) c = static_cast<char>(rng() % 9);
  return d;
}

TEST(TmFile, PrimeLayoutIsYUVOrder) {
  std::string data(ColorTable::kSize, '\0');
  data[ColorTable::boxIndex(3, 10, 20)] = 7;
  const Result<TmFile> f = parseTm(kPrimeHeader + data, "t.tm");
  ASSERT_TRUE(f.ok()) << f.error();
  EXPECT_EQ(f->layout, TmLayout::kYuvPrime);
  EXPECT_EQ(f->table.box(3, 10, 20), 7);
  EXPECT_EQ(f->table.classify(3 * 16, 10 * 4, 20 * 4), 7);
}

TEST(TmFile, SwappedLayoutStoresVBeforeU) {
  std::string data(ColorTable::kSize, '\0');
  data[(3 * 64 + 20) * 64 + 10] = 7;  // file order [y][v][u]: v = 20, u = 10
  const Result<TmFile> f = parseTm(kSwappedHeader + data, "t.tm");
  ASSERT_TRUE(f.ok()) << f.error();
  EXPECT_EQ(f->layout, TmLayout::kYuvSwapped);
  EXPECT_EQ(f->table.box(3, 10, 20), 7);
  EXPECT_EQ(f->table.box(3, 20, 10), 0);
}

TEST(TmFile, BothLayoutsRoundTripByteForByte) {
  for (const std::string& header : {kPrimeHeader, kSwappedHeader}) {
    const std::string bytes = header + randomData(3);
    const Result<TmFile> f = parseTm(bytes, "t.tm");
    ASSERT_TRUE(f.ok()) << f.error();
    EXPECT_EQ(serializeTm(*f), bytes);
  }
  // A table written in one layout reads back equal in the other.
  TmFile f = parseTm(kPrimeHeader + randomData(4), "t.tm").value();
  f.layout = TmLayout::kYuvSwapped;
  f.header.clear();
  const std::string swapped = serializeTm(f);
  EXPECT_EQ(swapped.substr(0, kSwappedHeader.size()), kSwappedHeader);
  EXPECT_TRUE(parseTm(swapped, "s.tm")->table == f.table);
}

void expectError(const std::string& bytes, const std::string& part) {
  const Result<TmFile> f = parseTm(bytes, "bad.tm");
  ASSERT_FALSE(f.ok()) << "expected: " << part;
  EXPECT_NE(f.error().find(part), std::string::npos) << f.error();
  EXPECT_EQ(f.error().rfind("bad.tm: ", 0), 0u) << "error names the file: " << f.error();
}

TEST(TmFile, BadFilesGiveClearErrors) {
  const std::string data = randomData(5);
  expectError(kPrimeHeader + data.substr(0, 1000), "short: 1000 bytes");
  expectError(kPrimeHeader + data + data.substr(0, 100), "long: 65636 bytes");
  expectError(kPrimeHeader + data + "\x01", "long");  // a non-padding byte
  expectError("TMAQ\nYUV'8\n16 64 64\n" + data, "not a CMVision .tm");
  expectError("TMAP\nRGB8\n16 64 64\n" + data, "unsupported .tm type 'RGB8'");
  expectError("TMAP\nYUV'8\n32 64 64\n" + data, "size line '32 64 64'");
  expectError("TMAP\nYUV'8\n", "no size line");
  expectError("", "not a CMVision .tm");
  // Padding that Tekkotsu's own loader skips is accepted and kept.
  const Result<TmFile> padded = parseTm(kSwappedHeader + data + std::string(1, '\0'), "p.tm");
  ASSERT_TRUE(padded.ok()) << padded.error();
  EXPECT_EQ(padded->trailer, std::string(1, '\0'));
}

TEST(TmFile, FailedWriteLeavesTheOldFileWhole) {
  ScratchDir dir;
  const std::string path = dir / "t.tm";
  const TmFile f = parseTm(kPrimeHeader + randomData(6), "t.tm").value();
  ASSERT_TRUE(writeTmFile(path, f).ok());
  EXPECT_EQ(readFileBytes(path).value(), serializeTm(f));
  EXPECT_FALSE(writeTmFile(dir / "missing/t.tm", f).ok());
  // A read-only folder makes the write fail; the old file stays as it was.
  fs::permissions(dir.path(), fs::perms::owner_read | fs::perms::owner_exec);
  if (::access((dir / "probe").c_str(), F_OK) != 0 && ::geteuid() != 0) {
    TmFile g = f;
    g.table.data()[0] = 8;
    EXPECT_FALSE(writeTmFile(path, g).ok());
    EXPECT_EQ(readFileBytes(path).value(), serializeTm(f));
  }
  fs::permissions(dir.path(), fs::perms::owner_all);
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename(), "t.tm") << "temporary file left behind";
  }
}

TEST(ColFile, ParsesTekkotsuLinesAndRejectsOthers) {
  const Result<std::vector<ColEntry>> e = parseCol(
      "0 (128 128 128) \"unclassified\" 8 1.00\r\n\n1 (1 2 3) \"dark blue\" 8 0.75\r\n", "c.col");
  ASSERT_TRUE(e.ok()) << e.error();
  ASSERT_EQ(e->size(), 2u);
  EXPECT_EQ((*e)[1].name, "dark blue");
  EXPECT_EQ((*e)[1].rgb[2], 3);
  EXPECT_DOUBLE_EQ((*e)[0].density, 1.0);
  EXPECT_EQ(parseCol(serializeCol(*e), "again")->size(), 2u);
  EXPECT_FALSE(parseCol("0 128 128 128 unclassified\n", "c.col").ok());
  EXPECT_FALSE(parseCol("0 (300 1 1) \"x\" 8 1\n", "c.col").ok());
  EXPECT_FALSE(parseCol("", "c.col").ok());
}

TEST(ColFile, ClassIndicesMustRunInOrder) {
  ScratchDir dir;
  ASSERT_TRUE(writeFileAtomic(dir / "gap.col", "0 (1 1 1) \"a\" 8 1\n2 (2 2 2) \"b\" 8 1\n").ok());
  const Result<std::vector<ColorClass>> c = readColFile(dir / "gap.col");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find("indices must run"), std::string::npos) << c.error();
}

// The real CMVision tables of the AIBO era (../shared/data/real/tekkotsu-aibo).
class TekkotsuData : public ::testing::Test {
 protected:
  void SetUp() override {
    if (dataDir().empty()) GTEST_SKIP() << "real data folder absent";
    dir_ = dataDir() + "/real/tekkotsu-aibo";
    if (!fs::is_directory(dir_)) GTEST_SKIP() << dir_ << " absent";
  }
  std::string dir_;
};

TEST_F(TekkotsuData, EveryTableLoadsAndSavesBackIdentical) {
  ScratchDir scratch;
  int tables = 0;
  std::set<TmLayout> layouts;
  for (const auto& e : fs::directory_iterator(dir_ + "/colortables")) {
    if (e.path().extension() != ".tm") continue;
    const std::string original = readFileBytes(e.path().string()).value();
    const Result<TmFile> f = readTmFile(e.path().string());
    ASSERT_TRUE(f.ok()) << f.error();
    layouts.insert(f->layout);
    const std::string out = scratch / e.path().filename().string();
    ASSERT_TRUE(writeTmFile(out, *f).ok());
    EXPECT_EQ(readFileBytes(out).value(), original) << e.path();
    ++tables;
  }
  EXPECT_GE(tables, 5);
  EXPECT_EQ(layouts.size(), 2u) << "both header variants are among the real tables";
}

TEST_F(TekkotsuData, ColFilesLoad) {
  for (const auto& e : fs::directory_iterator(dir_ + "/colortables")) {
    if (e.path().extension() != ".col") continue;
    const Result<std::vector<ColorClass>> c = readColFile(e.path().string());
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_EQ((*c)[0].name, "unclassified") << e.path();
  }
}

// ttt.tm (tic-tac-toe colours, YUV8 layout) on the tic-tac-toe floor frame:
// the carpet is mostly green, the eggs orange, lines and eggs are not green.
TEST_F(TekkotsuData, TicTacToeTableClassifiesItsFloorImage) {
  const TmFile f = readTmFile(dir_ + "/colortables/ttt.tm").value();
  const std::vector<ColorClass> classes = readColFile(dir_ + "/colortables/ttt.col").value();
  const YuvImage img =
      readImage(dir_ + "/images/tools__easytrain__test5.png", ImageFileFormat::kYuvPng).value();
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(img.width()) * img.height());
  ASSERT_TRUE(classifyImage(f.table, img.view(), labels.data(), img.width()).ok());
  std::vector<int> count(classes.size(), 0);
  for (std::uint8_t l : labels) ++count.at(l);
  const double n = static_cast<double>(labels.size());
  const int green = 2, orange = 3;
  ASSERT_EQ(classes[green].name, "green");
  ASSERT_EQ(classes[orange].name, "orange");
  EXPECT_GT(count[green] / n, 0.35);
  EXPECT_GT(count[orange] / n, 0.03);
  EXPECT_LT(count[green] / n, 0.8);  // lines and eggs are something else
  // The image centre row crosses carpet; the bottom-left egg is orange.
  EXPECT_EQ(labels[static_cast<std::size_t>(img.height() - 30) * img.width() + 20], green);
}

}  // namespace
}  // namespace vsonar::io
