// ByteStream: poll()-based reads on a file descriptor, so that a blocked read
// notices Cancel() and a FIFO never blocks its opener.
#include "io/byte_stream.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <limits>
#include <thread>

#include "io/diagnostics.h"

namespace dualheading::io {
namespace {

constexpr int kPollSliceMs = 50;  // how late a blocked read may notice Cancel()

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int ConnectTcp(const std::string& spec, double timeout_s) {
  const std::string rest = spec.substr(6);  // after "tcp://"
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon + 1 >= rest.size())
    throw ParseError(spec, 0, "expected tcp://host:port");
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* list = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &list); rc != 0)
    throw ParseError(spec, 0, std::string("cannot resolve: ") + gai_strerror(rc));
  const double deadline = NowS() + timeout_s;
  std::string last_error = "no address";
  for (;;) {
    for (addrinfo* a = list; a != nullptr; a = a->ai_next) {
      const int fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
      if (fd < 0) continue;
      if (connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
        freeaddrinfo(list);
        return fd;
      }
      last_error = std::strerror(errno);
      close(fd);
    }
    if (NowS() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  freeaddrinfo(list);
  throw ParseError(spec, 0, "cannot connect: " + last_error);
}

}  // namespace

std::unique_ptr<ByteStream> ByteStream::Open(const std::string& spec, const Options& options) {
  if (spec.rfind("tcp://", 0) == 0) {
    const int fd = ConnectTcp(spec, options.connect_timeout_s);
    return std::unique_ptr<ByteStream>(new ByteStream(fd, Kind::kTcp, spec, options));
  }
  struct stat st {};
  if (stat(spec.c_str(), &st) != 0) throw ParseError(spec, 0, "cannot open file");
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
    eof_ = true;  // end of file, writer or server closed, or a read error
  }
  return false;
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
