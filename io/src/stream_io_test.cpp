#include "vsonar/io/stream_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "test_paths.hpp"

namespace vsonar::io {
namespace {

using testing::ScratchDir;

TEST(OdometryCsv, ReadsRowsSkippingHeaderCommentsAndBlankLines) {
  ScratchDir dir;
  std::ofstream(dir / "o.csv")
      << "t,x,y,theta\n# logged by the robot\n\n0.0,1,2,0.5\n 0.032 , 1.01,2,0.5\r\n"
         "0.064,nan,2,0.5\n";
  const auto rows = readOdometryCsv(dir / "o.csv");
  ASSERT_TRUE(rows.ok()) << rows.error();
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_EQ((*rows)[0].line, 4);
  EXPECT_DOUBLE_EQ((*rows)[1].x, 1.01);
  EXPECT_DOUBLE_EQ((*rows)[1].t, 0.032);
  EXPECT_TRUE(std::isnan((*rows)[2].x));  // parsed: the tracker skips it
}

TEST(OdometryCsv, MalformedLinesAreErrorsNamingTheLine) {
  ScratchDir dir;
  for (const char* text :
       {"0,0,0\n", "0,0,0,0\n1,0,0,0,0\n", "t,x,y,theta\nt,x,y,theta\n", "0,0,0,zero\n"}) {
    std::ofstream(dir / "o.csv") << text;
    const auto rows = readOdometryCsv(dir / "o.csv");
    ASSERT_FALSE(rows.ok()) << text;
    EXPECT_NE(rows.error().find("o.csv:"), std::string::npos) << rows.error();
    EXPECT_NE(rows.error().find("expected four numbers"), std::string::npos) << rows.error();
  }
  EXPECT_FALSE(readOdometryCsv(dir / "missing.csv").ok());
}

TEST(PosesJsonl, ReadsPosesAndNamesBadLines) {
  ScratchDir dir;
  std::ofstream(dir / "p.jsonl") << R"({"t": 0.0, "xyz": [0.05, 0, 0.2], "rpy": [0, 0.35, 0]})"
                                 << "\n\n"
                                 << R"({"t": 0.04, "xyz": [0.05, 0, 0.2], "rpy": [0, null, 0]})"
                                 << "\n";
  const auto poses = readPosesJsonl(dir / "p.jsonl");
  ASSERT_TRUE(poses.ok()) << poses.error();
  ASSERT_EQ(poses->size(), 2u);
  EXPECT_TRUE((*poses)[0].finite);
  EXPECT_NEAR((*poses)[0].robot_T_camera.translation().z(), 0.2, 1e-12);
  EXPECT_FALSE((*poses)[1].finite);
  EXPECT_EQ((*poses)[1].line, 3);
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {{"{\"t\": 0, \"xyz\": [0, 0, 0.2]}\n", "p.jsonl:1: needs \"rpy\""},
               {"{\"xyz\": [0, 0, 0.2], \"rpy\": [0, 0, 0]}\n", "p.jsonl:1: needs \"t\""},
               {"{\"t\": 0, \"xyz\": [0, 0], \"rpy\": [0, 0, 0]}\n", "needs \"xyz\""},
               {"[1, 2]\n", "not a JSON object"},
               {"{\"t\": 0\n", "not a JSON object"}};
  for (const Case& c : cases) {
    std::ofstream(dir / "p.jsonl") << c.text;
    const auto r = readPosesJsonl(dir / "p.jsonl");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.error().find(c.message), std::string::npos) << r.error();
  }
}

TEST(PosesJsonl, NearestUsablePoseWithinTheTolerance) {
  std::vector<PoseSample> poses;
  for (int i = 0; i < 5; ++i) {
    PoseSample p;
    p.line = i + 1;
    p.t = i * 0.1;
    p.robot_T_camera = Eigen::Isometry3d(Eigen::Translation3d(i, 0, 0.2));
    poses.push_back(p);
  }
  poses[2].finite = false;  // NaN
  poses[3].t = 0.05;        // back in time
  std::vector<std::string> skipped;
  const std::vector<PoseSample> usable = usablePoses(poses, "p.jsonl", skipped);
  ASSERT_EQ(usable.size(), 3u);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_EQ(skipped[0], "p.jsonl:3: a value is not finite; pose skipped");
  EXPECT_EQ(skipped[1], "p.jsonl:4: the stamp does not advance; pose skipped");
  EXPECT_NEAR(poseAt(usable, 0.11, 0.02)->translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(poseAt(usable, 0.39, 0.02)->translation().x(), 4.0, 1e-12);
  EXPECT_FALSE(poseAt(usable, 0.2, 0.02).has_value());  // the NaN pose's stamp: none near
  EXPECT_FALSE(poseAt(usable, -1.0, 0.02).has_value());
  EXPECT_FALSE(poseAt({}, 0.0, 1.0).has_value());
}

TEST(FrameSource, FolderFramesInNameOrderAtTheGivenRate) {
  ScratchDir dir;
  std::filesystem::create_directories(dir / "f");
  RgbImage img{4, 2, std::vector<std::uint8_t>(24, 100)};
  for (const char* name : {"b.png", "a.png", "c.png"})
    ASSERT_TRUE(writePng(dir / ("f/" + std::string(name)), img).ok());
  std::ofstream(dir / "f/notes.txt") << "not a frame";
  FrameSourceOptions o;
  o.fps = 10;
  auto source = FrameSource::open(dir / "f", o);
  ASSERT_TRUE(source.ok()) << source.error();
  EXPECT_EQ((*source)->frameCount(), 3);
  EXPECT_FALSE((*source)->live());
  Frame f;
  std::string message;
  std::vector<std::string> names;
  while ((*source)->next(f, message) == FrameRead::kFrame) {
    EXPECT_NEAR(f.t, f.index * 0.1, 1e-12);
    EXPECT_EQ(f.image.width(), 4);
    names.push_back(f.name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"a.png", "b.png", "c.png"}));
  FrameSourceOptions bad;
  bad.fps = -1;
  EXPECT_FALSE(FrameSource::open(dir / "f", bad).ok());
}

}  // namespace
}  // namespace vsonar::io
