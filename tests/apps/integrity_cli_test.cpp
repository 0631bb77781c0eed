// Field integrity of the command line (issue 13), each point from the CLI on
// inputs this test makes: every numeric option of every subcommand refuses
// nan, inf, huge and out-of-range values with a short message; fuse and
// simulate refuse step and epoch counts beyond their limits; an --output that
// is an input (same inode: hard link, ./x, symlink) is refused and the input
// kept; failed writes (/dev/full, stdout to /dev/full) exit 1 naming the file;
// batch outputs appear only complete (OUT.partial, renamed at the end); live
// runs end by themselves (FIFO without a writer, idle files), a refused TCP
// connection exits 2 and --live-reconnect picks up a server that starts late
// and one that drops the connection; zerobaseline exits 1 when its check
// fails. Every CLI run is under `timeout` so nothing can hang CI.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/rinex/rinex_obs_writer.h"
#include "popen_cli.h"
#include "test_lines.h"
#include "test_paths.h"

namespace dualheading {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kDir = test::DataPath("real/septentrio_static_1m/");
const std::string kPairArgs = " --nav " + kDir + "base.nav --baseline-length 0.9902";

// The CLI with stderr kept, killed after `limit_s` (exit 124 then fails the test).
test::CliRun Cli(const std::string& args, int limit_s = 120) {
  return test::RunProgramCapturingStderr(
      "timeout " + std::to_string(limit_s) + " " + test::CliPath(), args);
}

using test::Exists;
using test::Slurp;

std::string Copy(const std::string& from, const std::string& name) {
  const std::string to = test::TmpPath(name);
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
  return to;
}

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// ---------------------------------------------------------------- options

const std::vector<std::string> kCommands = {"solve",
                                            "fuse",
                                            "simulate",
                                            "allan",
                                            "budget",
                                            "calibrate-wheels",
                                            "calibrate-baseline",
                                            "calibrate-mount",
                                            "info",
                                            "zerobaseline",
                                            "plot heading",
                                            "plot error",
                                            "plot solution-space",
                                            "plot trajectory",
                                            "plot allan"};

// The numeric options `command --help` lists (CLI11 shows their type).
std::vector<std::string> NumericOptions(const std::string& command) {
  static const std::regex kOption(R"(^\s+(?:-\w,\s*)?(--[a-z0-9-]+)\s+(FLOAT|INT|UINT)\b)");
  std::vector<std::string> names;
  std::istringstream in(Cli(command + " --help").out);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, kOption)) names.push_back(m[1]);
  }
  return names;
}

// A refusal that names the option, with short numbers (CLI11's Range once
// printed the largest double in 309 digits).
void ExpectReadableRefusal(const std::string& command, const std::string& option,
                           const std::string& value) {
  const auto run = Cli(command + " " + option + "=" + value, 30);
  EXPECT_EQ(run.exit_code, 2) << command << " " << option << " " << value << "\n" << run.err;
  EXPECT_NE(run.err.find(option), std::string::npos)
      << command << " " << option << " " << value << "\n"
      << run.err;
  EXPECT_FALSE(std::regex_search(run.err, std::regex("[0-9]{16}")))
      << command << " " << option << " " << value << "\n"
      << run.err;
  EXPECT_LT(run.err.size(), 400u) << run.err;
}

TEST(IntegrityCli, EveryNumericOptionRefusesNonFiniteAndHugeValues) {
  std::size_t total = 0;
  for (const auto& command : kCommands) {
    const auto options = NumericOptions(command);
    total += options.size();
    for (const auto& option : options)
      for (const char* value : {"nan", "inf", "-inf", "1e308", "-1e308", "1e999"})
        ExpectReadableRefusal(command, option, value);
  }
  // The help parsing found the options (solve alone has more than 15).
  EXPECT_GE(total, 45u);
}

TEST(IntegrityCli, OutOfRangeValuesAreRefusedWithTheirLimits) {
  struct Case {
    std::string command, option, value, limits;
  };
  const std::vector<Case> cases = {
      {"solve", "--mounting-yaw-deg", "180.5", "[-180, 180] deg"},
      {"solve", "--mounting-pitch-deg", "-91", "[-90, 90] deg"},
      {"solve", "--ratio-threshold", "0.5", "[1, 1000]"},
      {"solve", "--phase-sigma-m", "0", "(0, 0.1] m"},
      {"solve", "--baseline-length", "0", "(0, 100] m"},
      {"solve", "--live-idle-exit-s", "0", "(0, 86400] s"},
      {"solve", "--live-timeout-s", "-1", "(0, 3600] s"},
      {"solve", "--live-reconnect-max-s", "1e5", "(0, 3600] s"},
      {"solve", "--elevation-mask-deg", "61", "[0, 60] deg"},
      {"fuse", "--step-s", "1e-6", "[0.001, 60] s"},
      {"fuse", "--ticks-per-rev", "0", "[1, 1e+06]"},
      {"fuse", "--mounting-yaw-deg", "270", "[-180, 180] deg"},
      {"budget", "--heading-sigma-deg", "-0.1", "[0, 180] deg"},
      {"calibrate-wheels", "--outlier-threshold", "0.5", "[1, 100]"},
      {"zerobaseline", "--elevation-mask-deg", "90", "[0, 60] deg"},
      {"plot heading", "--width-px", "1e9", "[64, 16384] px"},
      {"plot solution-space", "--epoch-index", "-1", "[0, 1e+07]"},
  };
  for (const auto& c : cases) {
    const auto run = Cli(c.command + " " + c.option + "=" + c.value, 30);
    EXPECT_EQ(run.exit_code, 2) << c.command << " " << c.option << " " << c.value;
    EXPECT_NE(run.err.find(c.option), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(c.limits), std::string::npos) << c.limits << "\n" << run.err;
  }
  // Counts must be whole numbers.
  const auto run = Cli("fuse --window-steps 2.5", 30);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not a whole number"), std::string::npos) << run.err;
}

// The reported case: every epoch came out `fixed` at 64.0000 deg.
TEST(IntegrityCli, HugeMountingYawWritesNoHeading) {
  const auto run = Cli("solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs" +
                       kPairArgs + " --mounting-yaw-deg 1e308");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_NE(run.err.find("1e+308 is outside [-180, 180] deg"), std::string::npos) << run.err;
}

// ------------------------------------------------------------ step bounds

struct FuseFiles {
  std::string imu, wheels, heading;
};

// A straight drive north at 2 m/s: IMU at `imu_hz`, wheels at 10 Hz, fixed
// headings at 1 Hz, over [0, span_s].
FuseFiles WriteFuseInputs(const std::string& tag, double span_s, double imu_hz) {
  FuseFiles f{test::TmpPath(tag + "_imu.csv"), test::TmpPath(tag + "_wheels.csv"),
              test::TmpPath(tag + "_heading.csv")};
  std::vector<io::ImuSample> imu;
  for (double t = 0; t <= span_s + 1e-9; t += 1.0 / imu_hz) {
    io::ImuSample s;
    s.time_s = t;
    s.accel_mps2 = {0, 0, 9.81};
    imu.push_back(s);
  }
  std::vector<io::WheelSample> wheels;
  constexpr double kTicksPerS = 2.0 / 2.0 * 1000.0;  // 2 m/s, 2 m circumference, 1000 ticks
  const double wheel_hz = span_s > 1000 ? 0.01 : 10.0;
  for (double t = 0; t <= span_s + 1e-9; t += 1.0 / wheel_hz) {
    const auto ticks = static_cast<long long>(t * kTicksPerS);
    wheels.push_back({t, ticks, ticks});
  }
  std::vector<io::HeadingRecord> headings;
  for (double t = 0; t <= std::min(span_s, 600.0) + 1e-9; t += 1.0) {
    io::HeadingRecord r;
    r.gps_week = 2300;
    r.tow_s = t;
    r.status = io::HeadingStatus::kFixed;
    r.heading_deg = 0.0;
    r.sigma_heading_deg = 0.2;
    r.sigma_pitch_deg = 0.4;
    r.length_m = 1.0;
    r.num_sats = 10;
    r.ratio = 5.0;
    headings.push_back(r);
  }
  EXPECT_TRUE(io::ImuCsv::Write(f.imu, imu));
  EXPECT_TRUE(io::WheelCsv::Write(f.wheels, wheels));
  EXPECT_TRUE(io::HeadingCsv::Write(f.heading, headings));
  return f;
}

std::string FuseArgs(const FuseFiles& f) {
  return "fuse --imu " + f.imu + " --wheels " + f.wheels + " --heading " + f.heading + " --batch";
}

TEST(IntegrityCli, FuseRefusesMoreStepsThanItsLimit) {
  // 3000 s at --step-s 0.001 would be 3e6 smoother states (2e5 allowed in
  // batch, 2e6 in the window).
  const FuseFiles f = WriteFuseInputs("fuse_long", 3000.0, 0.1);
  const auto t0 = Clock::now();
  const auto run = Cli(FuseArgs(f) + " --step-s 0.001 --output " + test::TmpPath("long.csv"), 60);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("3e+06 smoother steps; the limit is 200000 with --batch"),
            std::string::npos)
      << run.err;
  // The window's limit is higher, still below 3e6.
  std::string window_args = FuseArgs(f);
  window_args.erase(window_args.find(" --batch"));
  const auto window =
      Cli(window_args + " --step-s 0.001 --output " + test::TmpPath("long.csv"), 60);
  EXPECT_EQ(window.exit_code, 2) << window.err;
  EXPECT_NE(window.err.find("the limit is 2e+06 (use a longer --step-s)"), std::string::npos)
      << window.err;
  EXPECT_LT(Clock::now() - t0, 20s);
  EXPECT_FALSE(Exists(test::TmpPath("long.csv")));
}

std::string ScenarioJson(double duration_s) {
  // Where and when the bundled Septentrio nav file has ephemerides.
  return R"({"platform": {"lat_deg": 35.1347, "lon_deg": 136.9776, "height_m": 105.0},
             "time": {"start": "2024-06-24 08:30:00", "duration_s": )" +
         std::to_string(duration_s) + R"(, "rate_hz": 1.0}})";
}

TEST(IntegrityCli, SimulateRefusesAnEndlessScenario) {
  const std::string scenario = test::WriteTmpFile("endless.json", ScenarioJson(1e9));
  const std::string out_dir = test::TmpPath("sim_endless");
  const auto t0 = Clock::now();
  const auto run = Cli(
      "simulate --nav " + kDir + "base.nav --scenario " + scenario + " --out-dir " + out_dir, 60);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("time.duration_s"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("the limit is 100000"), std::string::npos) << run.err;
  EXPECT_LT(Clock::now() - t0, 10s);
  EXPECT_FALSE(Exists(out_dir + "/base.obs"));
}

// ------------------------------------------------------- output == input

TEST(IntegrityCli, SolveRefusesAnOutputThatIsAnInput) {
  const std::string rover = Copy(kDir + "rover.obs", "victim_rover.obs");
  const std::string before = Slurp(rover);
  const std::string hard = test::TmpPath("victim_hard.obs");
  const std::string soft = test::TmpPath("victim_soft.obs");
  std::remove(hard.c_str());
  std::remove(soft.c_str());
  ASSERT_EQ(link(rover.c_str(), hard.c_str()), 0);
  ASSERT_EQ(symlink(rover.c_str(), soft.c_str()), 0);
  const std::filesystem::path p(rover);
  const std::string dotted = p.parent_path().string() + "/./" + p.filename().string();
  for (const auto& output : {rover, hard, soft, dotted}) {
    const auto run = Cli("solve --base " + kDir + "base.obs --rover " + rover + kPairArgs +
                         " --output " + output);
    EXPECT_EQ(run.exit_code, 2) << output << "\n" << run.err;
    EXPECT_NE(run.err.find("is the same file as the input"), std::string::npos) << run.err;
  }
  // --nav and --base too, and in live mode.
  const std::string nav = Copy(kDir + "base.nav", "victim.nav");
  auto run = Cli("solve --base " + kDir + "base.obs --rover " + rover + " --nav " + nav +
                 " --baseline-length 0.9902 --output " + nav);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  run = Cli("solve --live --base " + rover + " --rover " + kDir + "rover.obs" + kPairArgs +
            " --output " + hard);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Slurp(rover), before);
  EXPECT_EQ(Slurp(nav), Slurp(kDir + "base.nav"));
}

TEST(IntegrityCli, FuseSimulateAndPlotRefuseAnOutputThatIsAnInput) {
  const FuseFiles f = WriteFuseInputs("fuse_victim", 60.0, 100.0);
  const std::string imu_before = Slurp(f.imu);
  const std::string imu_link = test::TmpPath("fuse_victim_link.csv");
  std::remove(imu_link.c_str());
  ASSERT_EQ(link(f.imu.c_str(), imu_link.c_str()), 0);
  for (const auto& output : {f.imu, imu_link, f.wheels, f.heading}) {
    const auto run = Cli(FuseArgs(f) + " --output " + output);
    EXPECT_EQ(run.exit_code, 2) << output << "\n" << run.err;
    EXPECT_NE(run.err.find("is the same file as the input"), std::string::npos) << run.err;
  }
  EXPECT_EQ(Slurp(f.imu), imu_before);

  const std::string nav = Copy(kDir + "base.nav", "sim_victim.nav");
  const std::string scenario = test::WriteTmpFile("sim_victim.json", ScenarioJson(10));
  auto run = Cli("simulate --nav " + nav + " --scenario " + scenario + " --out-dir " +
                 test::TmpPath("sim_victim") + " --imu-out " + nav);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Slurp(nav), Slurp(kDir + "base.nav"));

  const std::string heading_csv = f.heading;
  const std::string heading_before = Slurp(heading_csv);
  const std::string png_link = test::TmpPath("heading_alias.png");
  std::remove(png_link.c_str());
  ASSERT_EQ(symlink(heading_csv.c_str(), png_link.c_str()), 0);
  run = Cli("plot heading --input " + heading_csv + " --output " + png_link);
  EXPECT_EQ(run.exit_code, 1) << run.err;  // plot reports output errors as failures
  EXPECT_NE(run.err.find("is the same file as the input"), std::string::npos) << run.err;
  EXPECT_EQ(Slurp(heading_csv), heading_before);
}

// ------------------------------------------------------------ failed writes

TEST(IntegrityCli, WritesToAFullDeviceExitOneNamingTheFile) {
  const std::string pair =
      "solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs" + kPairArgs + " --quiet";
  auto run = Cli(pair + " --output /dev/full");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("/dev/full"), std::string::npos) << run.err;
  run = Cli(pair + " >/dev/full");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("standard output"), std::string::npos) << run.err;

  const FuseFiles f = WriteFuseInputs("fuse_full", 60.0, 100.0);
  run = Cli(FuseArgs(f) + " --output /dev/full");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("/dev/full"), std::string::npos) << run.err;

  // Results printed on stdout are outputs too.
  for (const std::string& args :
       {std::string("budget --json"), "allan --imu " + f.imu + " --json",
        "info " + kDir + "base.obs", "info --json " + kDir + "base.obs"}) {
    run = Cli(args + " >/dev/full");
    EXPECT_EQ(run.exit_code, 1) << args << "\n" << run.err;
    EXPECT_NE(run.err.find("error writing standard output"), std::string::npos) << run.err;
  }

  // An image to a full device (through a symlink, as the name needs .png).
  const std::string full_png = test::TmpPath("full.png");
  std::remove(full_png.c_str());
  ASSERT_EQ(symlink("/dev/full", full_png.c_str()), 0);
  run = Cli("plot heading --input " + f.heading + " --output " + full_png);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(full_png), std::string::npos) << run.err;

  // The simulator's IMU CSV.
  const std::string scenario = test::DataPath("scenarios/vehicle_paper_loop.json");
  run = Cli("simulate --nav " + kDir + "base.nav --scenario " + scenario + " --out-dir " +
            test::TmpPath("sim_full") + " --imu-out /dev/full");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_FALSE(Exists(test::TmpPath("sim_full") + "/base.obs"));  // nothing renamed
}

// ------------------------------------------------------ partial, then rename

TEST(IntegrityCli, BatchOutputAppearsOnlyWhenComplete) {
  const std::string out = test::TmpPath("complete.csv");
  std::remove(out.c_str());
  auto run = Cli("solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs" + kPairArgs +
                 " --quiet --output " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(CountLines(Slurp(out)), 302);  // header + 301 epochs
  EXPECT_FALSE(Exists(out + ".partial"));

  // A run whose writes fail after 20 kB (a file size limit, like a disk
  // filling up) exits 1 naming the file, keeps the previous complete file
  // and leaves no partial one.
  const std::string old_text = Slurp(out);
  run =
      test::RunProgramCapturingStderr("ulimit -f 20; trap '' XFSZ; timeout 120 " + test::CliPath(),
                                      "solve --base " + kDir + "base.obs --rover " + kDir +
                                          "rover.obs" + kPairArgs + " --quiet --output " + out);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(out), std::string::npos) << run.err;
  EXPECT_TRUE(Slurp(out) == old_text) << "the complete file was replaced";
  EXPECT_FALSE(Exists(out + ".partial"));
}

// Frozen and killed half way: the output name never holds a partial file.
TEST(IntegrityCli, InterruptedRunLeavesNoFileUnderTheOutputName) {
  const std::string out = test::TmpPath("interrupted.csv");
  std::remove(out.c_str());
  std::remove((out + ".partial").c_str());
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string base = kDir + "base.obs", rover = kDir + "rover.obs", nav = kDir + "base.nav";
    execl(test::CliPath().c_str(), "dualheading", "solve", "--base", base.c_str(), "--rover",
          rover.c_str(), "--nav", nav.c_str(), "--baseline-length", "0.9902", "--quiet", "--output",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Stop the process as soon as its partial file exists (epochs being written).
  bool stopped = false;
  for (auto deadline = Clock::now() + 30s; Clock::now() < deadline && !Exists(out);) {
    if (Exists(out + ".partial")) {
      kill(pid, SIGSTOP);
      stopped = true;
      break;
    }
    std::this_thread::sleep_for(200us);
  }
  const bool final_name_seen_while_running = Exists(out);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!stopped) GTEST_SKIP() << "the run ended before it could be interrupted";
  EXPECT_FALSE(final_name_seen_while_running);
  EXPECT_FALSE(Exists(out));              // killed: never renamed
  EXPECT_TRUE(Exists(out + ".partial"));  // what there is, named as unfinished
}

// ------------------------------------------------------------- live ends

// A loopback listener on `port` (0: any) accepting up to `chunks.size()`
// connections one after the other, sending chunk k to the k-th and closing
// it; starts listening after `delay`.
class LateServer {
 public:
  LateServer(int port, std::chrono::milliseconds delay, std::vector<std::string> chunks)
      : port_(port) {
    thread_ = std::thread([this, delay, chunks = std::move(chunks)] {
      std::this_thread::sleep_for(delay);
      const int fd = socket(AF_INET, SOCK_STREAM, 0);
      const int one = 1;
      setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      a.sin_port = htons(static_cast<std::uint16_t>(port_));
      if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd, 1) != 0) {
        close(fd);
        return;
      }
      for (const auto& chunk : chunks) {
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 20000) <= 0) break;
        const int c = accept(fd, nullptr, nullptr);
        if (c < 0) break;
        ++accepted_;
        std::size_t done = 0;
        while (done < chunk.size()) {
          const ssize_t n = send(c, chunk.data() + done, chunk.size() - done, MSG_NOSIGNAL);
          if (n <= 0) break;
          done += static_cast<std::size_t>(n);
        }
        close(c);
      }
      close(fd);
    });
  }
  ~LateServer() { thread_.join(); }
  int accepted() const { return accepted_; }

 private:
  int port_;
  std::atomic<int> accepted_{0};
  std::thread thread_;
};

// A loopback port that was free a moment ago (bound, then closed).
int ClosedPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

TEST(IntegrityCli, LiveFifoWithoutWriterEndsAfterTheIdleTime) {
  const std::string base = test::TmpPath("nowriter_base.fifo");
  const std::string rover = test::TmpPath("nowriter_rover.fifo");
  for (const auto& f : {base, rover}) {
    unlink(f.c_str());
    ASSERT_EQ(mkfifo(f.c_str(), 0600), 0);
  }
  const auto t0 = Clock::now();
  const auto run =
      Cli("solve --live --live-idle-exit-s 1 --base " + base + " --rover " + rover + kPairArgs, 30);
  const auto took = Clock::now() - t0;
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("no epoch received"), std::string::npos) << run.err;
  EXPECT_LT(took, 10s);
}

TEST(IntegrityCli, LiveOrdinaryFilesEndByDefault) {
  // No --live-idle-exit-s: complete files end after the default 10 s idle.
  const auto t0 = Clock::now();
  const auto run =
      Cli("solve --live --base " + kDir + "base.obs --rover " + kDir + "rover.obs" + kPairArgs, 60);
  const auto took = Clock::now() - t0;
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(CountLines(run.out), 302);
  EXPECT_NE(run.err.find("ended after the idle timeout"), std::string::npos) << run.err;
  EXPECT_GE(took, 9s);
  EXPECT_LT(took, 40s);
}

TEST(IntegrityCli, LiveMaxDurationEndsARun) {
  const std::string base = test::TmpPath("maxdur_base.fifo");
  unlink(base.c_str());
  ASSERT_EQ(mkfifo(base.c_str(), 0600), 0);
  const auto t0 = Clock::now();
  const auto run = Cli("solve --live --live-max-duration-s 1 --live-idle-exit-s 60 --base " + base +
                           " --rover " + kDir + "rover.obs" + kPairArgs,
                       30);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("ended after --live-max-duration-s"), std::string::npos) << run.err;
  EXPECT_LT(Clock::now() - t0, 10s);
}

TEST(IntegrityCli, LiveRefusedConnectionExitsTwoWithAMessage) {
  const int port = ClosedPort();
  const std::string spec = "tcp://127.0.0.1:" + std::to_string(port);
  const auto t0 = Clock::now();
  const auto run = Cli("solve --live --live-connect-timeout-s 0.5 --base " + spec + " --rover " +
                           kDir + "rover.obs" + kPairArgs,
                       30);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(spec), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("cannot connect"), std::string::npos) << run.err;
  EXPECT_LT(Clock::now() - t0, 10s);
}

// The base server starts 1.5 s after the CLI and drops the connection half
// way (header and 150 epochs, then the rest on the next connection).
TEST(IntegrityCli, LiveReconnectFindsALateServerAndResumesAfterADrop) {
  std::signal(SIGPIPE, SIG_IGN);
  const std::string base = Slurp(kDir + "base.obs");
  std::size_t half = 0;
  for (int k = 0; k <= 150; ++k) half = base.find("\n> ", half + 1);
  ASSERT_NE(half, std::string::npos);
  const int base_port = ClosedPort();
  LateServer server(base_port, 1500ms, {base.substr(0, half + 1), base.substr(half + 1)});
  const std::string spec = "tcp://127.0.0.1:" + std::to_string(base_port);
  const auto run =
      Cli("solve --live --live-reconnect --live-reconnect-initial-s 0.1 "
          "--live-reconnect-max-s 0.4 --live-idle-exit-s 3 --base " +
              spec + " --rover " + kDir + "rover.obs" + kPairArgs,
          60);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(server.accepted(), 2);
  EXPECT_EQ(CountLines(run.out), 302) << run.err;  // header + all 301 base epochs
  int fixed = 0;
  for (std::size_t p = run.out.find(",fixed,"); p != std::string::npos;
       p = run.out.find(",fixed,", p + 1))
    ++fixed;
  EXPECT_GE(fixed, 290) << run.out.substr(0, 400);

  // Without --live-reconnect the late server is not waited for.
  const int other = ClosedPort();
  const auto refused = Cli("solve --live --live-connect-timeout-s 0.2 --base tcp://127.0.0.1:" +
                               std::to_string(other) + " --rover " + kDir + "rover.obs" + kPairArgs,
                           30);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
}

// ---------------------------------------------------------- zerobaseline

TEST(IntegrityCli, ZeroBaselineExitsOneWhenTheCheckFails) {
  // The same log with one satellite's L1 phase shifted by half a cycle.
  io::RinexObsReader reader(kDir + "base.obs");
  const std::string shifted = test::TmpPath("zb_half.obs");
  {
    io::RinexObsWriter writer(shifted, reader.header());
    io::ObsEpoch epoch;
    while (reader.Next(&epoch)) {
      for (io::SatObs& sat : epoch.sats)
        if (sat.sat == io::SatId{io::GnssSystem::kGps, 5})
          for (io::SignalObs& sig : sat.signals)
            if (sig.signal.band == '1') sig.phase_cycles += 0.5;
      writer.Write(epoch);
    }
  }
  const auto run =
      Cli("zerobaseline --a " + kDir + "base.obs --b " + shifted + " --nav " + kDir + "base.nav");
  EXPECT_EQ(run.exit_code, 1) << run.out;
  EXPECT_NE(run.err.find("check failed"), std::string::npos) << run.err;
  const auto ok = Cli("zerobaseline --a " + kDir + "base.obs --b " + kDir + "base.obs --nav " +
                      kDir + "base.nav");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

}  // namespace
}  // namespace dualheading
