// HeadingWriter's ISO 8601 time columns (ExtraColumn::Kind::kIsoGpst,
// kIsoUtc): text after the numeric extras in CSV, a string in JSON lines,
// UTC 18 s behind GPST in 2024, and a CSV that HeadingCsv still reads.
#include <gtest/gtest.h>

#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/output/heading_writer.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

HeadingRecord Record() {
  HeadingRecord r;
  r.gps_week = 2320;
  r.tow_s = 116400.25;
  r.status = HeadingStatus::kFixed;
  r.heading_deg = 193.0;
  r.sigma_heading_deg = 0.05;
  r.sigma_pitch_deg = 0.1;
  r.length_m = 0.99;
  r.num_sats = 20;
  r.ratio = 9;
  return r;
}

const std::vector<ExtraColumn> kColumns = {{"latency_ms", 2},
                                           {"time_gpst", 3, ExtraColumn::Kind::kIsoGpst},
                                           {"time_utc", 3, ExtraColumn::Kind::kIsoUtc}};

TEST(HeadingWriterTimeColumn, CsvEndsWithGpstAndUtc) {
  const std::string line = HeadingWriter::Format(Record(), HeadingFormat::kCsv, kColumns, {1.5});
  EXPECT_NE(line.find(",1.50,2024-06-24T08:20:00.250,2024-06-24T08:19:42.250Z"), std::string::npos)
      << line;
  const std::string header = HeadingWriter::CsvHeader(kColumns);
  EXPECT_NE(header.find(",latency_ms,time_gpst,time_utc"), std::string::npos) << header;
}

TEST(HeadingWriterTimeColumn, JsonFieldsAreStrings) {
  const std::string line =
      HeadingWriter::Format(Record(), HeadingFormat::kJsonLines, kColumns, {1.5});
  EXPECT_NE(line.find("\"latency_ms\":1.50,\"time_gpst\":\"2024-06-24T08:20:00.250\","
                      "\"time_utc\":\"2024-06-24T08:19:42.250Z\"}"),
            std::string::npos)
      << line;
}

TEST(HeadingWriterTimeColumn, HeadingCsvReadsPastTheColumns) {
  const std::string path = test::TmpPath("time_columns.csv");
  {
    HeadingWriter writer(path, HeadingFormat::kCsv, kColumns);
    writer.Write(Record(), {1.5});
    writer.Close();
  }
  const auto records = HeadingCsv::Read(path);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_DOUBLE_EQ(records[0].tow_s, 116400.25);
  EXPECT_EQ(records[0].status, HeadingStatus::kFixed);
}

}  // namespace
}  // namespace dualheading::io
