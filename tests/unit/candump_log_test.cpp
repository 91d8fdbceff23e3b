// candump -L log lines: every kind can-utils writes, and one clear status for each kind of garbage.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "robogan/can/candump_log.hpp"

namespace can = robogan::can;
using can::LogParseStatus;

namespace {
LogParseStatus parse(const std::string& line, can::LogRecord* rec) {
  return can::parse_candump_line(line.data(), line.size(), rec);
}
LogParseStatus parse(const std::string& line) {
  can::LogRecord rec;
  return parse(line, &rec);
}
std::string format(const can::LogRecord& r) {
  char buf[200];
  const std::size_t n = can::format_candump_line(r, buf, sizeof buf);
  return std::string(buf, n);
}
}  // namespace

TEST(CandumpLog, ParsesEveryKindOfLine) {
  can::LogRecord r;
  ASSERT_EQ(parse("(1700000000.123456) can0 714#0502000164000105", &r), LogParseStatus::kOk);
  EXPECT_EQ(r.time_us, 1700000000123456);
  EXPECT_STREQ(r.iface, "can0");
  EXPECT_EQ(r.frame.id, 0x714u);
  EXPECT_EQ(r.frame.len, 8);
  EXPECT_EQ(r.frame.data[7], 0x05);
  EXPECT_FALSE(r.frame.extended || r.frame.remote || r.frame.error || r.frame.fd);
  ASSERT_EQ(parse("(1.5) vcan0 12345678#DE.AD", &r), LogParseStatus::kOk);
  EXPECT_EQ(r.time_us, 1500000);
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x12345678u);
  EXPECT_EQ(r.frame.len, 2);
  ASSERT_EQ(parse("(0.000001) can0 123#R", &r), LogParseStatus::kOk);
  EXPECT_TRUE(r.frame.remote);
  ASSERT_EQ(parse("(0.000001) can0 123#R3", &r), LogParseStatus::kOk);
  EXPECT_EQ(r.frame.len, 3);
  ASSERT_EQ(parse("(0.000001) can0 123#", &r), LogParseStatus::kOk);
  EXPECT_EQ(r.frame.len, 0);
  ASSERT_EQ(parse("(10.000000) can0 20000040#0000000000000000", &r), LogParseStatus::kOk);
  EXPECT_TRUE(r.frame.error);
  EXPECT_EQ(r.frame.id, 0x40u);
  ASSERT_EQ(parse("(10.000000) can0 123##1" + std::string(24 * 2, 'A'), &r), LogParseStatus::kOk);
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.len, 24);
  EXPECT_EQ(parse("  (1.0) can0 123#00  \r\n"), LogParseStatus::kOk);
  // The direction flag newer candump and python-can's CanutilsLogWriter append.
  ASSERT_EQ(parse("(1.0) vcan0 701#0501000064000164 R", &r), LogParseStatus::kOk);
  EXPECT_EQ(r.frame.len, 8);
  EXPECT_EQ(r.frame.data[7], 0x64);
  ASSERT_EQ(parse("(1.0) vcan0 123#R T", &r), LogParseStatus::kOk);
  EXPECT_TRUE(r.frame.remote);
  EXPECT_EQ(parse(""), LogParseStatus::kBlank);
  EXPECT_EQ(parse(" \t\r"), LogParseStatus::kBlank);
}

TEST(CandumpLog, NamesEachKindOfGarbage) {
  EXPECT_EQ(parse("hello"), LogParseStatus::kBadTimestamp);
  EXPECT_EQ(parse("1700000000.1 can0 123#00"), LogParseStatus::kBadTimestamp);
  EXPECT_EQ(parse("(1700000000) can0 123#00"), LogParseStatus::kBadTimestamp);
  EXPECT_EQ(parse("(17.x) can0 123#00"), LogParseStatus::kBadTimestamp);
  EXPECT_EQ(parse("(1.0)"), LogParseStatus::kBadInterface);
  EXPECT_EQ(parse("(1.0) averyveryverylongname 123#00"), LogParseStatus::kBadInterface);
  // found by the fuzzer: a NUL or control byte in the name would be cut off when written back
  EXPECT_EQ(parse(std::string("(1.0) ca") + '\0' + "n0 123#00"), LogParseStatus::kBadInterface);
  EXPECT_EQ(parse("(1.0) ca\x18n0 123#00"), LogParseStatus::kBadInterface);
  EXPECT_EQ(parse("(1.0) can/0 123#00"), LogParseStatus::kBadInterface);
  EXPECT_EQ(parse("(1.0) can0"), LogParseStatus::kBadIdentifier);
  EXPECT_EQ(parse("(1.0) can0 12#00"), LogParseStatus::kBadIdentifier);
  EXPECT_EQ(parse("(1.0) can0 800#00"), LogParseStatus::kBadIdentifier);
  EXPECT_EQ(parse("(1.0) can0 123456789#00"), LogParseStatus::kBadIdentifier);
  EXPECT_EQ(parse("(1.0) can0 C0000000#00"), LogParseStatus::kBadIdentifier);
  EXPECT_EQ(parse("(1.0) can0 12G#00"), LogParseStatus::kBadIdentifier);
  EXPECT_EQ(parse("(1.0) can0 123#0"), LogParseStatus::kBadData);
  EXPECT_EQ(parse("(1.0) can0 123#XY"), LogParseStatus::kBadData);
  EXPECT_EQ(parse("(1.0) can0 123#000000000000000000"), LogParseStatus::kBadData);  // 9 bytes
  EXPECT_EQ(parse("(1.0) can0 123#00 trailing"), LogParseStatus::kBadData);
  EXPECT_EQ(parse("(1.0) can0 123#00 R R"), LogParseStatus::kBadData);
  EXPECT_EQ(parse("(1.0) can0 123#00 X"), LogParseStatus::kBadData);
  EXPECT_EQ(parse("(1.0) can0 123#R00"), LogParseStatus::kBadData);
}

TEST(CandumpLog, FormatsWhatItParses) {
  for (const char* line : {"(1700000000.123456) can0 714#0502000164000105", "(1.000001) vcan0 12345678#DEAD",
                           "(2.000000) can0 123#R", "(2.000000) can0 123#R3", "(10.000000) can0 20000040#0000000000000000",
                           "(3.250000) can0 6A0#"}) {
    can::LogRecord r;
    ASSERT_EQ(parse(line, &r), LogParseStatus::kOk) << line;
    EXPECT_EQ(format(r), line);
  }
  can::LogRecord r;
  ASSERT_EQ(parse("(1.0) can0 714#0502000164000105", &r), LogParseStatus::kOk);
  char tiny[10];
  EXPECT_EQ(can::format_candump_line(r, tiny, sizeof tiny), 0u);
}
