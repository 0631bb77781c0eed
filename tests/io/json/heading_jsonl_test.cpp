// HeadingJsonl: what HeadingWriter writes as JSON lines reads back into the
// records the CSV gives (none rows with null fields, extra fields read
// past); bad lines are skipped with warnings naming file and line; a file
// of no records is an error; ReadHeadingFile picks the format by content.
#include "dualheading/io/json/heading_jsonl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "dualheading/io/output/heading_writer.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

std::vector<HeadingRecord> Records() {
  std::vector<HeadingRecord> out;
  for (int i = 0; i < 4; ++i) {
    HeadingRecord r;
    r.gps_week = 2320;
    r.tow_s = 116400.0 + i;
    r.time_s = 2320 * 604800.0 + r.tow_s;
    r.status = i == 2   ? HeadingStatus::kNone
               : i == 1 ? HeadingStatus::kFloat
                        : HeadingStatus::kFixed;
    r.heading_deg = 193.0 + i;
    r.pitch_deg = 0.5;
    r.sigma_heading_deg = 0.05 * (i + 1);
    r.sigma_pitch_deg = 0.1;
    r.length_m = 0.99;
    r.num_sats = 20 + i;
    r.ratio = 9;
    r.reason = i == 1 ? "ratio" : "";
    if (r.status == HeadingStatus::kNone) {
      r.heading_deg = r.pitch_deg = r.sigma_heading_deg = r.sigma_pitch_deg = NAN;
      r.reason = "no_ephemeris";
    }
    out.push_back(r);
  }
  return out;
}

std::string Write(const std::string& name, HeadingFormat format) {
  const std::string path = test::TmpPath(name);
  HeadingWriter writer(path, format,
                       {{"latency_ms", 2}, {"time_utc", 3, ExtraColumn::Kind::kIsoUtc}});
  for (const auto& r : Records()) writer.Write(r, {1.25});
  writer.Close();
  return path;
}

TEST(HeadingJsonl, ReadsWhatTheWriterWritesLikeTheCsv) {
  const auto from_json = ReadHeadingFile(Write("h.jsonl", HeadingFormat::kJsonLines));
  const auto from_csv = ReadHeadingFile(Write("h.csv", HeadingFormat::kCsv));
  ASSERT_EQ(from_json.size(), 4u);
  ASSERT_EQ(from_csv.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto &j = from_json[i], &c = from_csv[i];
    EXPECT_EQ(j.gps_week, c.gps_week);
    EXPECT_DOUBLE_EQ(j.tow_s, c.tow_s);
    EXPECT_DOUBLE_EQ(j.time_s, c.time_s);
    EXPECT_EQ(j.status, c.status);
    EXPECT_EQ(j.num_sats, c.num_sats);
    EXPECT_EQ(j.reason, c.reason);
    if (c.status == HeadingStatus::kNone) {
      EXPECT_TRUE(std::isnan(j.heading_deg));
      continue;
    }
    EXPECT_DOUBLE_EQ(j.heading_deg, c.heading_deg);
    EXPECT_DOUBLE_EQ(j.sigma_heading_deg, c.sigma_heading_deg);
  }
}

TEST(HeadingJsonl, BadLinesAreWarnedAndSkipped) {
  const std::string path = test::WriteTmpFile(
      "bad.jsonl",
      "{\"gps_week\":2320,\"tow_s\":10,\"status\":\"fixed\",\"heading_deg\":1,"
      "\"sigma_heading_deg\":0.1}\n"
      "not json\n"
      "\n"
      "{\"gps_week\":2320,\"tow_s\":11,\"status\":\"maybe\"}\n"
      "{\"gps_week\":2320,\"tow_s\":12,\"status\":\"fixed\",\"heading_deg\":\"x\"}\n"
      "{\"gps_week\":2320,\"tow_s\":9,\"status\":\"none\"}\n"
      "{\"gps_week\":2320,\"tow_s\":13,\"status\":\"none\",\"heading_deg\":null}\n");
  WarningLog warnings;
  const auto records = HeadingJsonl::Read(path, &warnings);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_DOUBLE_EQ(records[1].tow_s, 13.0);
  ASSERT_EQ(warnings.count(), 4u);
  EXPECT_NE(warnings.messages()[0].find(path + ":2:"), std::string::npos) << warnings.messages()[0];
  EXPECT_NE(warnings.messages()[3].find(":6: earlier than"), std::string::npos)
      << warnings.messages()[3];
}

TEST(HeadingJsonl, NoRecordIsAnError) {
  const std::string path = test::WriteTmpFile("empty.jsonl", "{\"a\":1}\n{}\n");
  EXPECT_THROW(HeadingJsonl::Read(path), ParseError);
  EXPECT_THROW(ReadHeadingFile(test::TmpPath("does_not_exist.jsonl")), ParseError);
}

}  // namespace
}  // namespace dualheading::io
