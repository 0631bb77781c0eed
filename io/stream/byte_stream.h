// ByteStream: a std::streambuf over a byte source that may still be growing
// or arriving: a regular file (optionally followed like `tail -f`), a FIFO,
// a TCP client connection ("tcp://host:port"), or a serial port
// ("serial:///dev/ttyUSB0?baud=115200", or the path of any character device). Reads block until at
// least one byte is there, the source ends, or Cancel() is called from another thread, so the
// observation readers' std::istream code works unchanged on live sources when each runs in its own
// thread. ReadAvailable() is the read the binary readers use: it returns what a read delivers
// instead of waiting for a full chunk.
//
// TCP with Options::reconnect: a refused connection and a connection the
// server closes (or that fails) are retried with exponential back-off
// (reconnect_initial_s doubling up to reconnect_max_s) until Cancel(); the
// stream then never ends by itself, so its reader needs another end
// condition (`solve --live`: the idle and overall timeouts). Bytes resume
// from the new connection; the binary readers resynchronise on the next
// frame header.
//
// Serial ports are set to raw mode (termios: no echo, no line editing, no
// translation of CR/LF, 8N1, receiver on, modem lines ignored) at the baud
// rate of the spec; a plain device path keeps the port's current rate. The
// stream ends when the device hangs up (a pty whose other side closed); a
// port that stays silent ends by its reader's idle timeout.
#pragma once

#include <atomic>
#include <cstddef>
#include <istream>
#include <memory>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

namespace dualheading::io {

class ByteStream : public std::streambuf {
 public:
  enum class Kind { kFile, kFifo, kTcp, kSerial };
  struct Options {
    // Regular files: at the end wait for the file to grow instead of
    // ending (the writer may still be appending). FIFOs end when the last
    // writer closes, TCP when the server closes.
    bool follow = false;
    // Followed files: how often to look for growth [s]. It bounds the
    // latency a followed file adds.
    double poll_interval_s = 0.01;
    // TCP: keep retrying the connection for this long [s] (the server may
    // start after us); then Open() throws "cannot connect".
    double connect_timeout_s = 5.0;
    // TCP: reconnect with back-off after a refused, failed or closed
    // connection instead of failing or ending (see above). The first
    // connection is then made by the first read, not by Open().
    bool reconnect = false;
    double reconnect_initial_s = 0.5;  // first back-off [s]
    double reconnect_max_s = 30.0;     // back-off doubles up to this [s]
    std::size_t buffer_bytes = 65536;
  };

  // `spec` is "tcp://host:port", "serial://PATH[?baud=N]" or a path (FIFO,
  // regular file, character device). A FIFO is opened without waiting for
  // its writer. Throws ParseError (line 0) when the source cannot be opened
  // or connected, or the baud rate is not one termios knows.
  static std::unique_ptr<ByteStream> Open(const std::string& spec, const Options& options);
  static std::unique_ptr<ByteStream> Open(const std::string& spec) { return Open(spec, Options()); }
  // Whether `spec` is a "serial://" spec, and its device path and baud rate
  // (0: keep the port's); false with the reason in `error` for a bad one.
  static bool IsSerialSpec(const std::string& spec) { return spec.rfind("serial://", 0) == 0; }
  static bool ParseSerialSpec(const std::string& spec, std::string* path, int* baud,
                              std::string* error);
  ~ByteStream() override;
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  // Thread-safe: a blocked read returns end of stream within ~50 ms, and so
  // do all later reads.
  void Cancel() { cancelled_ = true; }
  bool cancelled() const { return cancelled_; }
  Kind kind() const { return kind_; }
  const std::string& name() const { return name_; }
  std::uint64_t bytes_read() const { return bytes_read_; }
  // TCP: connections made so far (more than 1 after reconnects).
  int connections() const { return connections_; }

  // Waits until `n` bytes are buffered or the stream ends (or
  // `max_wait_s` > 0 passes) and returns the buffered bytes (possibly more
  // or fewer than `n`) without consuming them, for format detection.
  std::string_view Peek(std::size_t n, double max_wait_s = 0.0);

 protected:
  int_type underflow() override;
  std::streamsize showmanyc() override;

 private:
  ByteStream(int fd, Kind kind, std::string name, const Options& options);
  // Appends bytes after egptr(); false at the end of the stream (or on
  // cancel, or when `deadline_s` of steady time passes with nothing read).
  bool Fill(double deadline_s);
  // Reconnecting TCP: (re)connects with back-off; false on cancel or when
  // `deadline_s` passes first.
  bool Reconnect(double deadline_s);

  int fd_ = -1;
  Kind kind_;
  std::string name_;
  Options options_;
  std::vector<char> buf_;
  std::atomic<bool> cancelled_{false};
  bool eof_ = false;
  std::uint64_t bytes_read_ = 0;
  std::atomic<int> connections_{0};
  double backoff_s_ = 0.0;  // next reconnect wait; 0 before the first failure
};

// std::istream owning its ByteStream.
class ByteIstream : public std::istream {
 public:
  explicit ByteIstream(std::unique_ptr<ByteStream> stream)
      : std::istream(stream.get()), stream_(std::move(stream)) {}
  ByteStream& stream() { return *stream_; }

 private:
  std::unique_ptr<ByteStream> stream_;
};

// Reads at least one and at most `max` bytes, blocking only until the first
// is there; 0 only at the end of the stream. Works on any std::istream (an
// ifstream delivers its buffered block) and leaves the stream state alone.
std::size_t ReadAvailable(std::istream& in, char* dst, std::size_t max);

}  // namespace dualheading::io
