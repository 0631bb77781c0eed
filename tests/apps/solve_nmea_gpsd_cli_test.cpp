// `solve --format nmea` on the real Septentrio pair, replayed into Debian's
// gpsd 3.22 by gpsfake and read back with `gpspipe -w`: every epoch's time
// reaches a TPV report, and every fixed epoch's heading and pitch reach an ATT
// report equal to the CSV solution within the NMEA rounding. Skipped only
// when gpsfake/gpspipe are not installed (scripts/bootstrap.sh installs
// them). Every process runs under `timeout`, gpsd on a free port. Also,
// without gpsd: --nmea-talker, and a wrong --baseline-length (every epoch
// float) writes time and position but no heading or pitch anywhere.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/gnss_time.h"
#include "popen_cli.h"
#include "test_paths.h"

namespace dualheading {
namespace {

using namespace std::chrono_literals;

const std::string kDir = test::DataPath("real/septentrio_static_1m/");
const std::string kPair = "--base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " +
                          kDir + "base.nav --baseline-length 0.9902 --quiet";

bool Installed(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// A loopback port nobody listens on now (gpsfake needs a number, not 0).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    close(fd);
    return -1;
  }
  close(fd);
  return ntohs(a.sin_port);
}

bool Accepts(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(fd);
  return ok;
}

// The number after "key": in a gpsd JSON line; NaN when absent.
double JsonNumber(const std::string& line, const std::string& key) {
  const auto at = line.find("\"" + key + "\":");
  return at == std::string::npos ? NAN : std::atof(line.c_str() + at + key.size() + 3);
}

std::string JsonString(const std::string& line, const std::string& key) {
  const auto at = line.find("\"" + key + "\":\"");
  if (at == std::string::npos) return "";
  const auto begin = at + key.size() + 4;
  return line.substr(begin, line.find('"', begin) - begin);
}

struct Attitude {
  std::string time;  // of the TPV before it (ATT carries none)
  double heading_deg, pitch_deg;
};

TEST(SolveNmeaGpsdCli, GpsdReportsHeadingPitchAndTime) {
  if (!Installed("gpsfake") || !Installed("gpspipe"))
    GTEST_SKIP() << "gpsfake/gpspipe not installed (apt-get install gpsd gpsd-clients)";
  std::signal(SIGPIPE, SIG_IGN);
  const std::string nmea = test::TmpPath("pair.nmea"), csv = test::TmpPath("pair.csv");
  ASSERT_EQ(test::RunCli("solve " + kPair + " --format nmea --output " + nmea).exit_code, 0);
  ASSERT_EQ(test::RunCli("solve " + kPair + " --output " + csv).exit_code, 0);
  // Our rows by their UTC time as gpsd writes it.
  std::map<std::string, io::HeadingRecord> rows;
  for (const auto& r : io::HeadingCsv::Read(csv)) {
    std::string t = io::GnssTime::FromWeekTow(r.gps_week, r.tow_s).ToString(io::TimeScale::kUtc);
    t[10] = 'T';
    rows[t + "Z"] = r;
  }
  ASSERT_EQ(rows.size(), 301u);
  int sentences = 0;
  {
    std::ifstream in(nmea);
    for (std::string line; std::getline(in, line);) ++sentences;
  }

  const int port = FreePort();
  ASSERT_GT(port, 0);
  // -i: one sentence per newline on stdin, so the feed starts only once
  // gpspipe watches (else the first epochs race gpspipe's connection);
  // -n: gpsd reads at once; -W 2: gpsfake ends 2 s after the last sentence.
  FILE* fake = popen(("timeout 60 gpsfake -1 -q -n -i -W 2 -s 115200 -P " + std::to_string(port) +
                      " " + nmea + " >/dev/null 2>&1")
                         .c_str(),
                     "w");
  ASSERT_NE(fake, nullptr);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!Accepts(port) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  FILE* pipe = popen(
      ("timeout 60 gpspipe -w --seconds 45 localhost:" + std::to_string(port) + " 2>/dev/null")
          .c_str(),
      "r");
  ASSERT_NE(pipe, nullptr);
  std::set<std::string> tpv_times;
  std::vector<Attitude> atts;
  std::string last_time;
  bool released = false;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) {
    const std::string line = buf;
    if (!released && line.find("\"class\":\"WATCH\"") != std::string::npos) {
      for (int i = 0; i < sentences + 10; ++i) std::fputc('\n', fake);
      std::fflush(fake);
      released = true;
    }
    if (line.find("\"class\":\"TPV\"") != std::string::npos) {
      last_time = JsonString(line, "time");
      if (!last_time.empty()) tpv_times.insert(last_time);
    }
    if (line.find("\"class\":\"ATT\"") != std::string::npos)
      atts.push_back({last_time, JsonNumber(line, "heading"), JsonNumber(line, "pitch")});
  }
  pclose(pipe);
  pclose(fake);
  ASSERT_TRUE(released) << "gpspipe never watched gpsd on port " << port;

  // Time: every epoch a TPV, nothing else.
  std::set<std::string> ours;
  for (const auto& [t, r] : rows) ours.insert(t);
  EXPECT_EQ(tpv_times, ours);
  // Heading and pitch: one ATT per fixed epoch (all of this pair), each equal
  // to the CSV's four decimals within the two NMEA carries.
  EXPECT_EQ(atts.size(), 301u);
  int matched = 0;
  for (const auto& a : atts) {
    const auto it = rows.find(a.time);
    ASSERT_NE(it, rows.end()) << "ATT after TPV " << a.time;
    ASSERT_EQ(it->second.status, io::HeadingStatus::kFixed) << a.time;
    EXPECT_NEAR(a.heading_deg, it->second.heading_deg, 0.0051) << a.time;
    EXPECT_NEAR(a.pitch_deg, it->second.pitch_deg, 0.0051) << a.time;
    ++matched;
  }
  EXPECT_EQ(matched, 301);
}

TEST(SolveNmeaCli, FloatEpochsGiveTimeAndPositionButNoHeadingOrPitch) {
  // 0.95 m instead of 0.9902 m: no epoch passes validation (all float).
  const std::string args = "--base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " +
                           kDir + "base.nav --baseline-length 0.95 --quiet";
  const std::string path = test::TmpPath("float.nmea");
  ASSERT_EQ(
      test::RunCli("solve " + args + " --format nmea --nmea-talker GP --output " + path).exit_code,
      0);
  std::map<std::string, int> count;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    ASSERT_EQ(line.back(), '\r') << line;
    const std::string type = line.substr(1, 5);
    ++count[type];
    if (type == "GPHDT") EXPECT_EQ(line.substr(0, 10), "$GPHDT,,T*") << line;
    if (type == "GPTHS") EXPECT_EQ(line.substr(0, 10), "$GPTHS,,V*") << line;
    if (type == "PASHR") EXPECT_EQ(line.substr(0, 22), "$PASHR,,,T,,,,,,,0,*10") << line;
    if (type == "GPGGA") EXPECT_NE(line.find(",N,13658."), std::string::npos) << line;
  }
  for (const char* type : {"GPZDA", "GPGGA", "GPRMC", "PASHR", "GPHDT", "GPTHS"})
    EXPECT_EQ(count[type], 301) << type;
  EXPECT_EQ(count.size(), 6u);
  // The talker is two upper-case letters.
  for (const char* bad : {"gn", "G", "GNS", "G1"}) {
    const auto run = test::RunCliCapturingStderr("solve " + args + " --format nmea --nmea-talker " +
                                                 bad + " --output " + path);
    EXPECT_EQ(run.exit_code, 2) << bad;
    EXPECT_NE(run.err.find("--nmea-talker: talker must be two upper-case letters"),
              std::string::npos)
        << run.err;
  }
}

}  // namespace
}  // namespace dualheading
