// KITTI raw date-time timestamps and SemanticKITTI times.txt.
#include <gtest/gtest.h>

#include <fstream>

#include "io_test_util.hpp"
#include "unilips/io/timestamps.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;

TEST(Timestamps, CivilDaysAndEpochSeconds) {
  EXPECT_EQ(daysFromCivil(1970, 1, 1), 0);
  EXPECT_EQ(daysFromCivil(1969, 12, 31), -1);
  EXPECT_EQ(daysFromCivil(2000, 2, 29), 11016);
  double t = -1;
  ASSERT_TRUE(parseDateTime("1970-01-01 00:00:00.000000000", t));
  EXPECT_EQ(t, 0.0);
  ASSERT_TRUE(parseDateTime("2000-03-01 00:00:00", t));
  EXPECT_EQ(t, 951868800.0);
  ASSERT_TRUE(parseDateTime("2011-09-26 13:10:51.158069617", t));
  EXPECT_NEAR(t, 1317042651.158069617, 1e-6);
  ASSERT_TRUE(parseDateTime("2011-09-26 13:10:51.5\r", t));  // CRLF files
  EXPECT_NEAR(t, 1317042651.5, 1e-6);
  for (const char* bad : {"2011-09-26", "2011-13-26 13:10:51.1", "2011-09-26 25:10:51.1",
                          "2011-09-26 13:10:51.", "2011-09-26 13:10:51.1234567890",
                          "2011-09-26T13:10:51.1", "2011-09-26 13:10:51.12x", "x"}) {
    EXPECT_FALSE(parseDateTime(bad, t)) << bad;
  }
}

TEST(Timestamps, FormatIsTheInverseOfParse) {
  EXPECT_EQ(formatDateTime(0.0), "1970-01-01 00:00:00.000000000");
  EXPECT_EQ(formatDateTime(951868799.25), "2000-02-29 23:59:59.250000000");
  EXPECT_EQ(formatDateTime(0.9999999996), "1970-01-01 00:00:01.000000000");  // carry
  double t = 0;
  ASSERT_TRUE(parseDateTime(formatDateTime(1317042651.158069617), t));
  EXPECT_NEAR(t, 1317042651.158069617, 1e-6);
}

TEST(Timestamps, RealVelodyneTimestampsRoundTrip) {
  const fs::path file = rawDrive() / "velodyne_points/timestamps.txt";
  const std::vector<double> t = readTimestamps(file);
  ASSERT_EQ(t.size(), 40u);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], 0.1035, 0.005) << i;
  TempDir tmp;
  writeTimestamps(tmp / "timestamps.txt", t);
  const std::vector<double> back = readTimestamps(tmp / "timestamps.txt");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(back[i], t[i], 1e-6) << i;
  // Same text as the original file up to the double's resolution (~0.24 us here).
  std::ifstream orig(file), copy(tmp / "timestamps.txt");
  std::string a, b;
  std::getline(orig, a);
  std::getline(copy, b);
  EXPECT_EQ(a.substr(0, 26), b.substr(0, 26));  // "2011-09-26 13:10:51.158069"
}

TEST(Timestamps, MalformedLineIsNamed) {
  TempDir tmp;
  std::ofstream(tmp / "timestamps.txt")
      << "2011-09-26 13:10:51.1\n2011-09-26 13:10:51.2\n2011/09/26 13:10:51.3\n";
  const std::string msg = inputErrorOf([&] { readTimestamps(tmp / "timestamps.txt"); });
  EXPECT_TRUE(contains(msg, (tmp / "timestamps.txt").string())) << msg;
  EXPECT_TRUE(contains(msg, "line 3: malformed timestamp")) << msg;
}

TEST(Timestamps, BackwardsTimeIsNamed) {
  TempDir tmp;
  std::ofstream(tmp / "timestamps.txt") << "2011-09-26 13:10:51.1\n\n2011-09-26 13:10:51.0\n";
  const std::string msg = inputErrorOf([&] { readTimestamps(tmp / "timestamps.txt"); });
  EXPECT_TRUE(contains(msg, "timestamp at line 3 goes backwards")) << msg;
}

TEST(TimesTxt, RealSemanticKittiAndErrors) {
  const std::vector<double> t = readTimesTxt(semanticKittiSeq() / "times.txt");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[2], 0.2073381);
  TempDir tmp;
  std::ofstream(tmp / "times.txt") << "0.0\n0.1\n0.05\n";
  EXPECT_TRUE(contains(inputErrorOf([&] { readTimesTxt(tmp / "times.txt"); }),
                       "timestamp at line 3 goes backwards"));
  std::ofstream(tmp / "times2.txt") << "0.0\n0.1 0.2\n";
  EXPECT_TRUE(contains(inputErrorOf([&] { readTimesTxt(tmp / "times2.txt"); }), "line 2"));
}

}  // namespace
}  // namespace unilips::io
