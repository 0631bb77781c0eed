// ByteStream: a followed file delivers what is appended later, a FIFO opens
// without its writer and ends when the writer closes, a TCP client reads a
// loopback server's bytes, Cancel() ends a blocked read, Peek leaves the bytes
// to read, and the RINEX and UBX readers give the same epochs from a stream
// (TCP, and a serial port: one side of a pty pair) as from the file; a serial
// port is put in raw mode so binary bytes pass unchanged. Every blocking step
// has a watchdog so nothing can hang.
#include "dualheading/io/stream/byte_stream.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/stream/live_obs_feed.h"
#include "dualheading/io/ubx/ubx_reader.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

using namespace std::chrono_literals;

// Cancels `stream` after `timeout` unless disarmed, so a bug cannot hang CI.
class Watchdog {
 public:
  Watchdog(ByteStream* stream, std::chrono::milliseconds timeout)
      : thread_([this, stream, timeout] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (!cv_.wait_for(lock, timeout, [this] { return done_; })) {
            fired_ = true;
            stream->Cancel();
          }
        }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  bool fired() const { return fired_; }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::atomic<bool> fired_{false};
  std::thread thread_;
};

std::string ReadAllBytes(ByteStream* s) {
  std::istream in(s);
  std::string out;
  char buf[300];
  while (const std::size_t n = ReadAvailable(in, buf, sizeof buf)) out.append(buf, n);
  return out;
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A loopback server on an ephemeral port that sends `data` in `chunk`-byte
// pieces to the first client, then closes.
class LoopbackServer {
 public:
  LoopbackServer(std::string data, std::size_t chunk) {
    listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    socklen_t len = sizeof addr;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    listen(listen_fd_, 1);
    thread_ = std::thread([this, data = std::move(data), chunk] {
      const int fd = accept(listen_fd_, nullptr, nullptr);
      if (fd < 0) return;
      for (std::size_t i = 0; i < data.size(); i += chunk) {
        const std::size_t n = std::min(chunk, data.size() - i);
        if (send(fd, data.data() + i, n, MSG_NOSIGNAL) != static_cast<ssize_t>(n)) break;
      }
      close(fd);
    });
  }
  ~LoopbackServer() {
    shutdown(listen_fd_, SHUT_RDWR);  // unblocks accept if no client came
    thread_.join();
    close(listen_fd_);
  }
  std::string spec() const { return "tcp://127.0.0.1:" + std::to_string(port_); }

 private:
  int listen_fd_ = -1;
  int port_ = 0;
  std::thread thread_;
};

TEST(ReadAvailable, ReturnsWhatAFileStreamHasAndZeroAtTheEnd) {
  std::istringstream in("abcdef");
  char buf[4];
  EXPECT_EQ(ReadAvailable(in, buf, 4), 4u);
  EXPECT_EQ(ReadAvailable(in, buf, 4), 2u);
  EXPECT_EQ(buf[1], 'f');
  EXPECT_EQ(ReadAvailable(in, buf, 4), 0u);
}

TEST(ByteStream, FollowedFileDeliversAppendedBytes) {
  const std::string path = test::TmpPath("growing.bin");
  { std::ofstream(path, std::ios::binary) << "first;"; }
  ByteStream::Options o;
  o.follow = true;
  auto s = ByteStream::Open(path, o);
  EXPECT_EQ(s->kind(), ByteStream::Kind::kFile);
  Watchdog dog(s.get(), 10s);
  std::thread writer([&] {
    std::this_thread::sleep_for(150ms);
    std::ofstream(path, std::ios::binary | std::ios::app) << "second;";
    std::this_thread::sleep_for(150ms);
    std::ofstream(path, std::ios::binary | std::ios::app) << "third";
  });
  std::istream in(s.get());
  std::string got;
  char buf[64];
  const auto start = std::chrono::steady_clock::now();
  while (got.size() < 17) {
    const std::size_t n = ReadAvailable(in, buf, sizeof buf);
    if (n == 0) break;
    got.append(buf, n);
  }
  const auto waited = std::chrono::steady_clock::now() - start;
  writer.join();
  EXPECT_EQ(got, "first;second;third");
  EXPECT_GE(waited, 250ms);  // it really waited for the appends
  EXPECT_FALSE(dog.fired());
  // At the end of a followed file a read blocks until Cancel().
  std::thread canceller([&] {
    std::this_thread::sleep_for(100ms);
    s->Cancel();
  });
  EXPECT_EQ(ReadAvailable(in, buf, sizeof buf), 0u);
  canceller.join();
}

TEST(ByteStream, UnfollowedFileEndsAtItsEnd) {
  const std::string path = test::TmpPath("plain.bin");
  { std::ofstream(path, std::ios::binary) << "0123456789"; }
  auto s = ByteStream::Open(path);
  Watchdog dog(s.get(), 10s);
  EXPECT_EQ(s->Peek(4), "0123456789");             // at least 4: one read gets all
  EXPECT_EQ(ReadAllBytes(s.get()), "0123456789");  // Peek consumed nothing
  EXPECT_FALSE(dog.fired());
}

TEST(ByteStream, FifoOpensWithoutWriterAndEndsWhenItCloses) {
  const std::string path = test::TmpPath("stream.fifo");
  unlink(path.c_str());
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  auto s = ByteStream::Open(path);  // must not wait for a writer
  EXPECT_EQ(s->kind(), ByteStream::Kind::kFifo);
  Watchdog dog(s.get(), 10s);
  std::thread writer([&] {
    std::this_thread::sleep_for(100ms);
    const int fd = open(path.c_str(), O_WRONLY);
    for (int i = 0; i < 5; ++i) {
      const std::string piece = "line " + std::to_string(i) + "\n";
      ASSERT_EQ(write(fd, piece.data(), piece.size()), static_cast<ssize_t>(piece.size()));
      std::this_thread::sleep_for(20ms);
    }
    close(fd);
  });
  std::istream in(s.get());
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  writer.join();
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[4], "line 4");
  EXPECT_FALSE(dog.fired());  // ended by the writer closing, not the watchdog
}

TEST(ByteStream, CancelEndsABlockedFifoReadQuickly) {
  const std::string path = test::TmpPath("idle.fifo");
  unlink(path.c_str());
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  auto s = ByteStream::Open(path);
  std::thread canceller([&] {
    std::this_thread::sleep_for(100ms);
    s->Cancel();
  });
  const auto start = std::chrono::steady_clock::now();
  std::istream in(s.get());
  char c;
  EXPECT_FALSE(in.get(c));
  const auto took = std::chrono::steady_clock::now() - start;
  canceller.join();
  EXPECT_LT(took, 1s);
  EXPECT_GE(took, 90ms);
}

TEST(ByteStream, TcpClientReadsLoopbackServer) {
  std::string data;
  for (int i = 0; i < 20000; ++i) data += static_cast<char>(i * 7 % 251);
  LoopbackServer server(data, 1000);
  auto s = ByteStream::Open(server.spec());
  EXPECT_EQ(s->kind(), ByteStream::Kind::kTcp);
  Watchdog dog(s.get(), 10s);
  EXPECT_EQ(ReadAllBytes(s.get()), data);
  EXPECT_EQ(s->bytes_read(), data.size());
  EXPECT_FALSE(dog.fired());
}

TEST(ByteStream, BadSpecsThrow) {
  EXPECT_THROW(ByteStream::Open(test::TmpPath("does_not_exist")), ParseError);
  EXPECT_THROW(ByteStream::Open("tcp://127.0.0.1"), ParseError);
  ByteStream::Options o;
  o.connect_timeout_s = 0.2;
  // Port 1 on loopback: nobody listens, connection refused until the timeout.
  EXPECT_THROW(ByteStream::Open("tcp://127.0.0.1:1", o), ParseError);
}

// A port nobody listens on (bound, then closed).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

// With reconnect: a server that is not there yet is waited for, a closed
// connection is re-opened, and the bytes of both connections arrive in order.
TEST(ByteStream, ReconnectWaitsForTheServerAndResumesAfterAClose) {
  const int port = FreePort();
  const std::string first(3000, 'a'), second(5000, 'b');
  std::thread server([&] {
    std::this_thread::sleep_for(400ms);  // refused until then
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    const bool listening =
        bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 && listen(fd, 1) == 0;
    for (const std::string* chunk : {&first, &second}) {
      if (!listening) break;
      const int c = accept(fd, nullptr, nullptr);
      if (c < 0) break;
      send(c, chunk->data(), chunk->size(), MSG_NOSIGNAL);
      close(c);
    }
    close(fd);
  });
  ByteStream::Options o;
  o.reconnect = true;
  o.reconnect_initial_s = 0.05;
  o.reconnect_max_s = 0.2;
  auto s = ByteStream::Open("tcp://127.0.0.1:" + std::to_string(port), o);
  EXPECT_EQ(s->connections(), 0);  // connected by the first read
  Watchdog dog(s.get(), 10s);
  std::istream in(s.get());
  std::string got;
  char buf[512];
  while (got.size() < first.size() + second.size()) {
    const std::size_t n = ReadAvailable(in, buf, sizeof buf);
    if (n == 0) break;
    got.append(buf, n);
  }
  server.join();
  EXPECT_EQ(got, first + second);
  EXPECT_EQ(s->connections(), 2);
  EXPECT_FALSE(dog.fired());
}

// A reconnecting stream never ends by itself; Cancel() ends its back-off.
TEST(ByteStream, CancelEndsAReconnectingStream) {
  ByteStream::Options o;
  o.reconnect = true;
  o.reconnect_initial_s = 5.0;  // one long wait after the first refusal
  auto s = ByteStream::Open("tcp://127.0.0.1:" + std::to_string(FreePort()), o);
  std::thread canceller([&] {
    std::this_thread::sleep_for(300ms);
    s->Cancel();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(ReadAllBytes(s.get()), "");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  canceller.join();
}

TEST(ByteStream, RinexReaderOverFifoMatchesFile) {
  const std::string file = test::DataPath("real/septentrio_static_1m/base.obs");
  const std::string path = test::TmpPath("rinex.fifo");
  unlink(path.c_str());
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  const std::string bytes = FileBytes(file);
  auto s = ByteStream::Open(path);
  ByteStream* raw = s.get();
  Watchdog dog(raw, 30s);
  std::thread writer([&] {
    const int fd = open(path.c_str(), O_WRONLY);
    for (std::size_t i = 0; i < bytes.size(); i += 4093) {
      const std::size_t n = std::min<std::size_t>(4093, bytes.size() - i);
      if (write(fd, bytes.data() + i, n) != static_cast<ssize_t>(n)) break;
    }
    close(fd);
  });
  RinexObsReader from_stream(std::make_unique<ByteIstream>(std::move(s)), path);
  RinexObsReader from_file(file);
  ObsEpoch a, b;
  int epochs = 0;
  while (from_file.Next(&a)) {
    ASSERT_TRUE(from_stream.Next(&b)) << "epoch " << epochs;
    ASSERT_EQ(a.time, b.time);
    ASSERT_EQ(a.sats.size(), b.sats.size());
    ++epochs;
  }
  EXPECT_FALSE(from_stream.Next(&b));
  writer.join();
  EXPECT_EQ(epochs, 301);
  EXPECT_FALSE(dog.fired());
}

TEST(ByteStream, UbxReaderOverTcpMatchesFile) {
  const std::string file =
      test::DataPath("ubx/pygnssutils_f9p_rawx_sfrbx/") + "pygpsdata_testobsnavdata.log";
  LoopbackServer server(FileBytes(file), 777);  // frames split across reads
  auto s = ByteStream::Open(server.spec());
  Watchdog dog(s.get(), 30s);
  UbxReader from_stream(std::make_unique<ByteIstream>(std::move(s)), server.spec(), nullptr,
                        UbxReader::Options());
  UbxReader from_file(file);
  ObsEpoch a, b;
  int epochs = 0;
  while (from_file.Next(&a)) {
    ASSERT_TRUE(from_stream.Next(&b));
    ASSERT_EQ(a.time, b.time);
    ASSERT_EQ(a.sats.size(), b.sats.size());
    ++epochs;
  }
  EXPECT_FALSE(from_stream.Next(&b));
  EXPECT_EQ(epochs, 75);
  EXPECT_EQ(from_stream.frames().summary().frames, from_file.frames().summary().frames);
  EXPECT_EQ(from_stream.frames().summary().checksum_failures, 0u);
  EXPECT_FALSE(dog.fired());
}

// A pty pair: what is written to `master` arrives at the terminal `slave`,
// as from a serial port's wire.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0) slave = ptsname(master);
  }
  ~Pty() { Close(); }
  void Close() {
    if (master >= 0) close(master);
    master = -1;
  }
  bool Write(const std::string& bytes, std::size_t chunk) {
    for (std::size_t done = 0; done < bytes.size();) {
      const ssize_t n = write(master, bytes.data() + done, std::min(chunk, bytes.size() - done));
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
};

TEST(ByteStream, SerialPortIsRawAndEndsWhenTheDeviceHangsUp) {
  Pty pty;
  ASSERT_FALSE(pty.slave.empty());
  auto s = ByteStream::Open("serial://" + pty.slave + "?baud=115200");
  EXPECT_EQ(s->kind(), ByteStream::Kind::kSerial);
  Watchdog dog(s.get(), 10s);
  {
    // The port's settings as the reader left them: raw 8N1 at 115200 baud.
    const int fd = open(pty.slave.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
    termios t{};
    ASSERT_EQ(tcgetattr(fd, &t), 0);
    close(fd);
    EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG), 0u);
    EXPECT_EQ(t.c_iflag & (ICRNL | IXON), 0u);
    EXPECT_EQ(cfgetispeed(&t), static_cast<speed_t>(B115200));
  }
  // CR, Ctrl-C, DEL and NUL: a cooked terminal would translate, signal,
  // erase or buffer them until a newline.
  const std::string bytes("\xb5\x62\r\x03\x7f\x00 no newline", 18);
  ASSERT_TRUE(pty.Write(bytes, bytes.size()));
  ByteIstream in(std::move(s));
  std::string got;
  char buf[64];
  while (got.size() < bytes.size()) {
    const std::size_t n = ReadAvailable(in, buf, sizeof buf);
    if (n == 0) break;
    got.append(buf, n);
  }
  EXPECT_EQ(got, bytes);
  pty.Close();  // the device hangs up: the stream ends
  EXPECT_EQ(ReadAvailable(in, buf, sizeof buf), 0u);
  EXPECT_FALSE(dog.fired());
}

TEST(ByteStream, SerialSpecs) {
  std::string path, error;
  int baud = -1;
  ASSERT_TRUE(ByteStream::ParseSerialSpec("serial:///dev/ttyUSB0", &path, &baud, &error));
  EXPECT_EQ(path, "/dev/ttyUSB0");
  EXPECT_EQ(baud, 0);  // keep the port's rate
  ASSERT_TRUE(
      ByteStream::ParseSerialSpec("serial:///dev/ttyACM1?baud=921600", &path, &baud, &error));
  EXPECT_EQ(baud, 921600);
  for (const char* bad : {"serial://", "serial:///dev/x?baud=123", "serial:///dev/x?baud=",
                          "serial:///dev/x?speed=9600", "serial:///dev/x?baud=96OO"}) {
    EXPECT_FALSE(ByteStream::ParseSerialSpec(bad, &path, &baud, &error)) << bad;
    EXPECT_NE(error.find("expected serial://PATH"), std::string::npos) << error;
  }
  EXPECT_THROW(ByteStream::Open("serial:///no/such/tty"), ParseError);
  const std::string file = test::DataPath("real/septentrio_static_1m/base.obs");
  try {
    ByteStream::Open("serial://" + file);
    FAIL() << "opened a regular file as a serial port";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("not a character device"), std::string::npos) << e.what();
  }
}

// The u-blox sample through a serial port (a pty) in 100-byte writes, as a
// receiver's UART delivers it: the same epochs as from the file.
TEST(ByteStream, UbxReaderOverSerialPortMatchesFile) {
  const std::string file =
      test::DataPath("ubx/pygnssutils_f9p_rawx_sfrbx/") + "pygpsdata_testobsnavdata.log";
  Pty pty;
  ASSERT_FALSE(pty.slave.empty());
  auto s = ByteStream::Open(pty.slave);  // a character device path works as well
  ASSERT_EQ(s->kind(), ByteStream::Kind::kSerial);
  Watchdog dog(s.get(), 30s);
  bool written = false;
  std::thread writer([&] { written = pty.Write(FileBytes(file), 100); });
  UbxReader from_stream(std::make_unique<ByteIstream>(std::move(s)), pty.slave, nullptr,
                        UbxReader::Options());
  UbxReader from_file(file);
  ObsEpoch a, b;
  int epochs = 0;
  while (from_file.Next(&a)) {
    ASSERT_TRUE(from_stream.Next(&b)) << "epoch " << epochs;
    ASSERT_EQ(a.time, b.time);
    ASSERT_EQ(a.sats.size(), b.sats.size());
    ++epochs;
  }
  writer.join();
  EXPECT_TRUE(written);
  pty.Close();
  EXPECT_FALSE(from_stream.Next(&b));
  EXPECT_EQ(epochs, 75);
  EXPECT_EQ(from_stream.frames().summary().checksum_failures, 0u);
  EXPECT_FALSE(dog.fired());
}

TEST(DetectObsFormatFromHead, NeedsTheFirstLineOrASync) {
  EXPECT_EQ(DetectObsFormatFromHead("     3.04           OBSERVATION DATA    M"),
            ObsFormat::kUnknown);  // first line not complete yet
  EXPECT_EQ(DetectObsFormatFromHead(
                "     3.04           OBSERVATION DATA    M                   RINEX VERSION / "
                "TYPE\n"),
            ObsFormat::kRinex);
  EXPECT_EQ(DetectObsFormatFromHead("$GNGGA,1*00\r\n\xB5\x62\x02\x15"), ObsFormat::kUbx);
  EXPECT_EQ(DetectObsFormatFromHead(std::string("\xD3\x00\x13", 3)), ObsFormat::kRtcm3);
}

}  // namespace
}  // namespace dualheading::io
