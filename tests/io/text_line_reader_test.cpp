// Tests of TextLineReader: the line cap, NUL padding and line ends.
#include "dualheading/io/text_line_reader.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace dualheading::io {
namespace {

std::vector<std::string> ReadAll(const std::string& text, WarningLog* log,
                                 std::size_t max = kMaxTextLineBytes) {
  std::istringstream in(text);
  TextLineReader r(&in, "t.txt", log, max);
  std::vector<std::string> lines;
  for (std::string l; r.Next(&l);) lines.push_back(l);
  return lines;
}

// Bytes taken from the stream (the buffer's position: tellg() answers -1 once
// the stream has failed).
std::streamoff Consumed(std::istringstream& in) {
  return in.rdbuf()->pubseekoff(0, std::ios::cur, std::ios::in);
}

TEST(TextLineReader, SplitsLinesAndStripsCarriageReturns) {
  WarningLog log;
  std::istringstream in("a\r\nbb\n\nccc");
  TextLineReader r(&in, "t.txt", &log);
  std::string l;
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "a");
  EXPECT_FALSE(r.last_line_unterminated());
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "bb");
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "");
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "ccc");
  EXPECT_EQ(r.line(), 4);
  EXPECT_TRUE(r.last_line_unterminated());
  EXPECT_FALSE(r.Next(&l));
  EXPECT_EQ(log.count(), 0u);
}

TEST(TextLineReader, LineAtTheLimitIsKeptOneLongerIsAParseErrorNamingTheLine) {
  WarningLog log;
  EXPECT_EQ(ReadAll("x\n" + std::string(100, 'y') + "\n", &log, 100).at(1).size(), 100u);
  try {
    ReadAll("x\n" + std::string(102, 'y') + "\nz\n", &log, 100);
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("t.txt:2: line longer than 100 bytes"), std::string::npos)
        << e.what();
  }
}

// An endless line (no '\n' ever) costs one buffer: the reader gives up at
// the limit instead of growing a string.
TEST(TextLineReader, EndlessLineWithoutLineEndStopsAtTheLimit) {
  std::istringstream in(std::string(1 << 20, 'a'));
  TextLineReader r(&in, "t.txt", nullptr);
  std::string l;
  EXPECT_THROW(r.Next(&l), ParseError);
  EXPECT_LT(Consumed(in), 1 << 18);  // of 1 MiB
}

TEST(TextLineReader, NulRunEndsTheFileWithOneWarningNamingItsLine) {
  WarningLog log;
  const std::string text = "one\ntwo\n" + std::string(1 << 20, '\0');
  std::istringstream in(text);
  TextLineReader r(&in, "t.txt", &log);
  std::vector<std::string> lines;
  for (std::string l; r.Next(&l);) lines.push_back(l);
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two"}));
  EXPECT_TRUE(r.ended_at_nul_padding());
  ASSERT_EQ(log.count(), 1u);
  EXPECT_EQ(log.messages()[0].rfind("t.txt:3: NUL bytes", 0), 0u) << log.messages()[0];
  // Stopped after the first buffer, not at the end of the megabyte.
  EXPECT_LT(Consumed(in), 1 << 18);
}

TEST(TextLineReader, LineCutByNulsIsDroppedAndAShortNulRunIsKept) {
  WarningLog log;
  EXPECT_EQ(ReadAll("one\ntw" + std::string(20, '\0') + "\nthree\n", &log),
            std::vector<std::string>{"one"});
  EXPECT_EQ(log.count(), 1u);
  WarningLog log2;
  const auto lines = ReadAll(std::string("a\0b\nc\n", 6), &log2);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], std::string("a\0b", 3));
  EXPECT_EQ(log2.count(), 0u);
}

}  // namespace
}  // namespace dualheading::io
