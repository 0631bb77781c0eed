// ByteStream: poll()-based reads on a file descriptor, so that a blocked read
// notices Cancel() and a FIFO never blocks its opener.
#include "dualheading/io/stream/byte_stream.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <limits>
#include <thread>

#include "dualheading/io/diagnostics.h"

namespace dualheading::io {
namespace {

constexpr int kPollSliceMs = 50;  // how late a blocked read may notice Cancel()

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Connects `fd` (non-blocking) to `a` within `timeout_s`, watching
// `cancelled`: a blocking connect to an unreachable host would wait minutes.
bool ConnectWithin(int fd, const addrinfo* a, double timeout_s, const std::atomic<bool>* cancelled,
                   std::string* error) {
  if (connect(fd, a->ai_addr, a->ai_addrlen) == 0) return true;
  if (errno != EINPROGRESS) {
    *error = std::string("cannot connect: ") + std::strerror(errno);
    return false;
  }
  const double deadline = NowS() + timeout_s;
  for (;;) {
    pollfd p{fd, POLLOUT, 0};
    const int rc = poll(&p, 1, kPollSliceMs);
    if (rc > 0) {
      int so_error = 0;
      socklen_t len = sizeof so_error;
      getsockopt(fd, SOL_SOCKET, SO_ERROR, &so_error, &len);
      if (so_error == 0) return true;
      *error = std::string("cannot connect: ") + std::strerror(so_error);
      return false;
    }
    if ((cancelled && *cancelled) || NowS() >= deadline) {
      *error = "cannot connect: no answer (unreachable host?)";
      return false;
    }
  }
}

// One connection attempt to each address of `spec`, each given `timeout_s`;
// the (non-blocking) socket, or -1 with the reason in `error`.
int TryConnectTcp(const std::string& spec, double timeout_s, const std::atomic<bool>* cancelled,
                  std::string* error) {
  const std::string rest = spec.substr(6);  // after "tcp://"
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon + 1 >= rest.size()) {
    *error = "expected tcp://host:port";
    return -1;
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* list = nullptr;
  if (const int rc =
          getaddrinfo(rest.substr(0, colon).c_str(), rest.substr(colon + 1).c_str(), &hints, &list);
      rc != 0) {
    *error = std::string("cannot resolve: ") + gai_strerror(rc);
    return -1;
  }
  int fd = -1;
  *error = "cannot connect: no address";
  for (addrinfo* a = list; a != nullptr && fd < 0; a = a->ai_next) {
    fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    if (!ConnectWithin(fd, a, timeout_s, cancelled, error)) {
      close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(list);
  return fd;
}

// Connects, retrying a refused connection for `timeout_s`; throws ParseError
// with the last reason.
int ConnectTcp(const std::string& spec, double timeout_s) {
  const double deadline = NowS() + timeout_s;
  for (;;) {
    std::string error;
    const int fd = TryConnectTcp(spec, std::max(0.1, deadline - NowS()), nullptr, &error);
    if (fd >= 0) return fd;
    if (error.rfind("cannot connect", 0) != 0 || NowS() >= deadline)
      throw ParseError(spec, 0, error);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// The termios constant of a baud rate; false for a rate it has none for.
bool BaudConstant(int baud, speed_t* out) {
  static const std::pair<int, speed_t> kRates[] = {
      {1200, B1200},       {2400, B2400},       {4800, B4800},       {9600, B9600},
      {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},
      {230400, B230400},   {460800, B460800},   {500000, B500000},   {576000, B576000},
      {921600, B921600},   {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000},
      {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000}};
  for (const auto& [rate, constant] : kRates)
    if (rate == baud) {
      *out = constant;
      return true;
    }
  return false;
}

// Raw 8N1 reception at `baud` (0: the current rate) on a terminal `fd`.
void MakeRaw(int fd, int baud, const std::string& spec) {
  termios t{};
  if (tcgetattr(fd, &t) != 0)
    throw ParseError(spec, 0,
                     std::string("cannot read the port settings: ") + std::strerror(errno));
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;  // no modem control; receiver on
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  if (baud > 0) {
    speed_t speed{};
    BaudConstant(baud, &speed);
    cfsetispeed(&t, speed);
    cfsetospeed(&t, speed);
  }
  if (tcsetattr(fd, TCSANOW, &t) != 0)
    throw ParseError(spec, 0, std::string("cannot set raw mode: ") + std::strerror(errno));
}

}  // namespace

bool ByteStream::ParseSerialSpec(const std::string& spec, std::string* path, int* baud,
                                 std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why + " (expected serial://PATH or serial://PATH?baud=N)";
    return false;
  };
  if (!IsSerialSpec(spec)) return fail("not a serial:// spec");
  const std::string rest = spec.substr(9);
  const auto query = rest.find('?');
  *path = rest.substr(0, query);
  *baud = 0;
  if (path->empty()) return fail("no device path");
  if (query == std::string::npos) return true;
  const std::string q = rest.substr(query + 1);
  if (q.rfind("baud=", 0) != 0) return fail("unknown parameter '" + q + "'");
  const std::string n = q.substr(5);
  speed_t unused{};
  if (n.empty() || n.size() > 7 || n.find_first_not_of("0123456789") != std::string::npos ||
      !BaudConstant(std::stoi(n), &unused))
    return fail("baud rate '" + n +
                "' is none of 1200 2400 4800 9600 19200 38400 57600 115200 230400 460800 "
                "500000 576000 921600 1000000 1152000 1500000 2000000 3000000 4000000");
  *baud = std::stoi(n);
  return true;
}

std::unique_ptr<ByteStream> ByteStream::Open(const std::string& spec, const Options& options) {
  if (spec.rfind("tcp://", 0) == 0 && options.reconnect) {
    // Connected by the first read, which Cancel() can interrupt; a bad spec
    // still fails here.
    if (spec.find(':', 6) == std::string::npos)
      throw ParseError(spec, 0, "expected tcp://host:port");
    return std::unique_ptr<ByteStream>(new ByteStream(-1, Kind::kTcp, spec, options));
  }
  if (spec.rfind("tcp://", 0) == 0) {
    const int fd = ConnectTcp(spec, options.connect_timeout_s);
    return std::unique_ptr<ByteStream>(new ByteStream(fd, Kind::kTcp, spec, options));
  }
  std::string path = spec;
  int baud = 0;
  if (IsSerialSpec(spec)) {
    std::string error;
    if (!ParseSerialSpec(spec, &path, &baud, &error)) throw ParseError(spec, 0, error);
  }
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw ParseError(spec, 0, IsSerialSpec(spec) ? "no such device" : "cannot open file");
  if (IsSerialSpec(spec) || S_ISCHR(st.st_mode)) {
    if (!S_ISCHR(st.st_mode)) throw ParseError(spec, 0, "is not a character device");
    // O_NOCTTY: the port must not become our controlling terminal.
    const int fd = open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw ParseError(spec, 0, std::string("cannot open: ") + std::strerror(errno));
    try {
      if (isatty(fd)) MakeRaw(fd, baud, spec);
    } catch (...) {
      close(fd);
      throw;
    }
    return std::unique_ptr<ByteStream>(new ByteStream(fd, Kind::kSerial, spec, options));
  }
  if (S_ISDIR(st.st_mode)) throw ParseError(spec, 0, "is a directory");
  const bool fifo = S_ISFIFO(st.st_mode);
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = open(spec.c_str(), O_RDONLY | O_CLOEXEC | (fifo ? O_NONBLOCK : 0));
  if (fd < 0) throw ParseError(spec, 0, std::string("cannot open: ") + std::strerror(errno));
  return std::unique_ptr<ByteStream>(
      new ByteStream(fd, fifo ? Kind::kFifo : Kind::kFile, spec, options));
}

ByteStream::ByteStream(int fd, Kind kind, std::string name, const Options& options)
    : fd_(fd), kind_(kind), name_(std::move(name)), options_(options) {
  if (fd_ >= 0 && kind_ == Kind::kTcp) connections_ = 1;
  buf_.resize(std::max<std::size_t>(options_.buffer_bytes, 64));
  setg(buf_.data(), buf_.data(), buf_.data());
}

ByteStream::~ByteStream() {
  if (fd_ >= 0) close(fd_);
}

bool ByteStream::Fill(double deadline_s) {
  // Keep the unread bytes, make room after them.
  const std::size_t unread = static_cast<std::size_t>(egptr() - gptr());
  if (gptr() != buf_.data()) {
    std::memmove(buf_.data(), gptr(), unread);
    setg(buf_.data(), buf_.data(), buf_.data() + unread);
  }
  if (unread == buf_.size()) {
    buf_.resize(buf_.size() * 2);
    setg(buf_.data(), buf_.data(), buf_.data() + unread);
  }
  char* dst = egptr();
  const std::size_t room = buf_.size() - unread;
  while (!eof_ && !cancelled_) {
    if (fd_ < 0 && !Reconnect(deadline_s)) return false;
    if (kind_ != Kind::kFile) {
      pollfd p{fd_, POLLIN, 0};
      const int rc = poll(&p, 1, kPollSliceMs);
      if (rc < 0 && errno != EINTR) break;
      if (rc <= 0) {
        if (NowS() >= deadline_s) return false;
        continue;
      }
    }
    const ssize_t n = read(fd_, dst, room);
    if (n > 0) {
      if (options_.reconnect) backoff_s_ = 0.0;  // a working connection: next loss retries at once
      bytes_read_ += static_cast<std::uint64_t>(n);
      setg(buf_.data(), gptr(), egptr() + n);
      return true;
    }
    if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    if (n == 0 && kind_ == Kind::kFile && options_.follow) {
      if (NowS() >= deadline_s) return false;
      std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_interval_s));
      continue;
    }
    if (kind_ == Kind::kTcp && options_.reconnect) {
      close(fd_);  // server closed or the connection failed: connect again
      fd_ = -1;
      continue;
    }
    eof_ = true;  // end of file, writer or server closed, or a read error
  }
  return false;
}

bool ByteStream::Reconnect(double deadline_s) {
  for (;;) {
    if (backoff_s_ > 0) {
      // Wait in slices so that Cancel() is noticed within one.
      const double until = NowS() + backoff_s_;
      while (!cancelled_ && NowS() < until) {
        if (NowS() >= deadline_s) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(
            std::max(1, std::min(kPollSliceMs, static_cast<int>(1e3 * (until - NowS()))))));
      }
    }
    if (cancelled_) return false;
    std::string error;
    constexpr double kAttemptTimeout_s = 10.0;  // one attempt to a silent host
    fd_ = TryConnectTcp(name_, kAttemptTimeout_s, &cancelled_, &error);
    // Doubles after each failure and after each lost connection, so a
    // server that accepts and drops at once is not hammered; a connection
    // that delivered data starts the next back-off afresh (Fill).
    backoff_s_ = backoff_s_ > 0 ? std::min(2 * backoff_s_, options_.reconnect_max_s)
                                : options_.reconnect_initial_s;
    if (fd_ >= 0) {
      ++connections_;
      return true;
    }
    if (NowS() >= deadline_s) return false;
  }
}

ByteStream::int_type ByteStream::underflow() {
  if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
  if (!Fill(std::numeric_limits<double>::infinity())) return traits_type::eof();
  return traits_type::to_int_type(*gptr());
}

std::streamsize ByteStream::showmanyc() { return eof_ || cancelled_ ? -1 : 0; }

std::string_view ByteStream::Peek(std::size_t n, double max_wait_s) {
  const double deadline =
      max_wait_s > 0 ? NowS() + max_wait_s : std::numeric_limits<double>::infinity();
  while (static_cast<std::size_t>(egptr() - gptr()) < n) {
    if (!Fill(deadline)) break;
  }
  return {gptr(), static_cast<std::size_t>(egptr() - gptr())};
}

std::size_t ReadAvailable(std::istream& in, char* dst, std::size_t max) {
  std::streambuf* sb = in.rdbuf();
  if (sb == nullptr || max == 0) return 0;
  if (std::streambuf::traits_type::eq_int_type(sb->sgetc(), std::streambuf::traits_type::eof()))
    return 0;
  std::streamsize avail = sb->in_avail();
  if (avail <= 0) avail = 1;
  const auto want = std::min<std::streamsize>(avail, static_cast<std::streamsize>(max));
  return static_cast<std::size_t>(sb->sgetn(dst, want));
}

}  // namespace dualheading::io
