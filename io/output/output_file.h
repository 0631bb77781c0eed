// OutputFile: one output of a run, written so that no input is ever
// overwritten, no failed write goes unnoticed and a reader never takes an
// unfinished file for a finished one.
//
//  - Batch (the default): a regular file, or a name that does not exist yet,
//    is written as PATH.partial and renamed to PATH by Commit() only. A run
//    that fails or is interrupted leaves PATH as it was (absent, or the old
//    file) and the destructor removes the partial file.
//  - Live (Options::atomic = false): PATH itself, because a consumer follows
//    it while it grows (`solve --live`).
//  - "-" is standard output. A path that exists but is no regular file (FIFO,
//    /dev/null, /dev/full, a terminal) is written in place: a rename would
//    replace the device. A symbolic link is followed: its target is written.
//  - Before anything is opened, PATH is compared with the run's inputs by
//    device and inode (st_dev, st_ino), so a hard link, "./x" for "x" and a
//    symlink are caught, not only an equal string.
//  - Every write is checked, and so are the flush and the close; a failure
//    throws OutputError naming PATH.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dualheading::io {

// A failed or refused output; what() starts with the file name.
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& message)
      : std::runtime_error(path + ": " + message), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class OutputFile {
 public:
  struct Options {
    // true: write PATH.partial, rename at Commit(). false: write PATH
    // directly (live output that a consumer follows).
    bool atomic = true;
    // false: do not open a stream; a writer that opens files by name
    // (RinexObsWriter, UbxWriter, cairo) writes write_path() itself and
    // Commit() only renames it.
    bool open_stream = true;
    // The run's inputs ("-" and tcp:// specs are skipped, serial://DEV is
    // DEV): the constructor refuses PATH when it is one of them.
    std::vector<std::string> inputs;
  };

  // Opens (or, with open_stream false, reserves) the output. Throws
  // OutputError when PATH is an input, a directory, or cannot be created.
  OutputFile(const std::string& path, const Options& options);
  explicit OutputFile(const std::string& path) : OutputFile(path, Options()) {}
  // Without Commit(): closes and removes the partial file (a failed run).
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // The stream to write (nullptr with open_stream false or after Commit()).
  std::FILE* stream() const { return file_; }
  // The name given, and the file the bytes go to now (PATH.partial in
  // batch mode for a regular file, else PATH).
  const std::string& path() const { return path_; }
  const std::string& write_path() const { return write_path_; }
  bool partial() const { return write_path_ != target_; }

  // Writes all of `bytes`; throws OutputError if the stream fails (the
  // partial file is then removed and Commit() throws too).
  void Write(std::string_view bytes);
  // Hands buffered bytes to the system; throws OutputError on failure.
  void Flush();
  // Flushes and closes the stream (checking both and every earlier write),
  // then renames the partial file to PATH. Throws OutputError on failure,
  // after removing the partial file.
  void Commit();
  // Closes without committing and removes the partial file.
  void Discard();

  // Empty when `path` names none of `inputs` (same st_dev and st_ino), else
  // the message "PATH is the same file as the input INPUT".
  static std::string CheckNotAnInput(const std::string& path,
                                     const std::vector<std::string>& inputs);
  // Both name one existing file (st_dev and st_ino equal).
  static bool SameFile(const std::string& a, const std::string& b);

 private:
  [[noreturn]] void Fail(const std::string& what);

  std::string path_;        // as given
  std::string target_;      // what Commit() produces (symlinks resolved)
  std::string write_path_;  // target_ or target_ + ".partial"
  std::FILE* file_ = nullptr;
  bool owns_file_ = false;  // false for stdout
  bool done_ = false;       // committed or discarded
  bool failed_ = false;     // a write failed: Commit() must not succeed
};

}  // namespace dualheading::io
