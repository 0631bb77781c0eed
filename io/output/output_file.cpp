// OutputFile: same-inode check, PATH.partial, checked writes, commit by rename.
#include "dualheading/io/output/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

namespace dualheading::io {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

// Inputs that are no file of this machine.
bool IsFileSpec(const std::string& spec) {
  return !spec.empty() && spec != "-" && spec.rfind("tcp://", 0) != 0;
}

// The file a spec reads: serial://PATH?baud=N reads PATH.
std::string FileOfSpec(const std::string& spec) {
  if (spec.rfind("serial://", 0) != 0) return spec;
  return spec.substr(9,
                     spec.find('?') == std::string::npos ? std::string::npos : spec.find('?') - 9);
}

}  // namespace

bool OutputFile::SameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (stat(a.c_str(), &sa) != 0 || stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

std::string OutputFile::CheckNotAnInput(const std::string& path,
                                        const std::vector<std::string>& inputs) {
  if (!IsFileSpec(path)) return {};
  for (const auto& input : inputs)
    if (IsFileSpec(input) && SameFile(path, FileOfSpec(input)))
      return path + " is the same file as the input " + input +
             "; refusing to overwrite an input (choose another output name)";
  return {};
}

OutputFile::OutputFile(const std::string& path, const Options& options)
    : path_(path), target_(path), write_path_(path) {
  if (path.empty()) throw OutputError("(empty name)", "no output file name given");
  if (path == "-") {
    file_ = options.open_stream ? stdout : nullptr;
    return;
  }
  if (const std::string why = CheckNotAnInput(path, options.inputs); !why.empty())
    throw OutputError(path, why.substr(path.size() + 1));
  struct stat st {};
  const bool exists = stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw OutputError(path, "is a directory");
  const bool regular_or_new = !exists || S_ISREG(st.st_mode);
  if (exists && regular_or_new) {
    // Through a symlink: the rename must replace its target, not the link.
    char resolved[PATH_MAX];
    if (realpath(path.c_str(), resolved) != nullptr) target_ = resolved;
  }
  write_path_ = target_;
  if (options.atomic && regular_or_new) {
    write_path_ = target_ + ".partial";
    if (!options.inputs.empty() && !CheckNotAnInput(write_path_, options.inputs).empty())
      throw OutputError(path, write_path_ + " is an input of this run");
    // A stale partial file of an earlier run (or a symlink planted there) is
    // replaced, never written through.
    if (unlink(write_path_.c_str()) != 0 && errno != ENOENT)
      throw OutputError(path, "cannot replace " + write_path_ + ": " + ErrnoText());
  }
  if (!options.open_stream) return;
  int flags = O_WRONLY | O_CREAT | O_CLOEXEC;
  if (partial())
    flags |= O_EXCL | O_NOFOLLOW;
  else if (regular_or_new)
    flags |= O_TRUNC;
  const mode_t mode = exists && regular_or_new ? (st.st_mode & 07777) : 0666;
  const int fd = open(write_path_.c_str(), flags, mode);
  if (fd < 0) throw OutputError(path, "cannot open for writing: " + ErrnoText());
  file_ = fdopen(fd, "w");
  if (file_ == nullptr) {
    close(fd);
    throw OutputError(path, "cannot open for writing: " + ErrnoText());
  }
  owns_file_ = true;
}

OutputFile::~OutputFile() {
  if (!done_) Discard();
}

void OutputFile::Fail(const std::string& what) {
  const std::string why = what + ": " + ErrnoText();
  failed_ = true;
  Discard();
  throw OutputError(path_ == "-" ? "standard output" : path_, why);
}

void OutputFile::Write(std::string_view bytes) {
  if (file_ == nullptr) throw OutputError(path_, "write after the file was closed");
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() || std::ferror(file_))
    Fail("write failed");
}

void OutputFile::Flush() {
  if (file_ != nullptr && (std::fflush(file_) != 0 || std::ferror(file_))) Fail("write failed");
}

void OutputFile::Commit() {
  if (failed_) throw OutputError(path_, "not written: an earlier write failed");
  if (done_) return;
  if (file_ != nullptr) {
    errno = 0;
    const bool written = std::fflush(file_) == 0 && !std::ferror(file_);
    if (!written) Fail("write failed");
    if (owns_file_) {
      std::FILE* f = file_;
      file_ = nullptr;
      if (std::fclose(f) != 0) Fail("closing failed");
    }
    file_ = nullptr;
  }
  if (partial() && std::rename(write_path_.c_str(), target_.c_str()) != 0)
    Fail("cannot rename " + write_path_ + " to " + target_);
  done_ = true;
}

void OutputFile::Discard() {
  if (done_) return;
  done_ = true;
  if (file_ != nullptr && owns_file_) std::fclose(file_);
  file_ = nullptr;
  if (partial()) unlink(write_path_.c_str());
}

}  // namespace dualheading::io
