// OutputFile: the partial file and its rename, removal on failure, checked
// writes (/dev/full), in-place writes to devices and live outputs, and the
// same-file check through a hard link, "./x" and a symlink.
#include "dualheading/io/output/output_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_lines.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

using test::Exists;
using test::Slurp;

TEST(OutputFile, WritesPartialAndRenamesOnCommit) {
  const std::string path = test::TmpPath("of_commit.csv");
  std::remove(path.c_str());
  OutputFile out(path);
  EXPECT_TRUE(out.partial());
  EXPECT_EQ(out.write_path(), path + ".partial");
  out.Write("a,b\n");
  std::fprintf(out.stream(), "%d,%d\n", 1, 2);
  // Until the commit only the partial file exists.
  EXPECT_FALSE(Exists(path));
  EXPECT_TRUE(Exists(path + ".partial"));
  out.Commit();
  EXPECT_EQ(Slurp(path), "a,b\n1,2\n");
  EXPECT_FALSE(Exists(path + ".partial"));
}

TEST(OutputFile, UncommittedRunLeavesTheOldFileAndNoPartial) {
  const std::string path = test::WriteTmpFile("of_old.csv", "old complete file\n");
  {
    OutputFile out(path);
    out.Write("half a new fi");
  }  // a failed run: destroyed without Commit()
  EXPECT_EQ(Slurp(path), "old complete file\n");
  EXPECT_FALSE(Exists(path + ".partial"));
}

TEST(OutputFile, StalePartialIsReplacedNotWrittenThrough) {
  const std::string path = test::TmpPath("of_stale.csv");
  const std::string victim = test::WriteTmpFile("of_victim.txt", "keep me\n");
  std::remove((path + ".partial").c_str());
  ASSERT_EQ(symlink(victim.c_str(), (path + ".partial").c_str()), 0);
  OutputFile out(path);
  out.Write("new\n");
  out.Commit();
  EXPECT_EQ(Slurp(path), "new\n");
  EXPECT_EQ(Slurp(victim), "keep me\n");
}

TEST(OutputFile, FullDeviceFailsAtTheLatestOnCommit) {
  OutputFile out("/dev/full");
  EXPECT_FALSE(out.partial());  // a device is written in place, never renamed over
  out.Write("x\n");             // buffered: may only fail at the flush
  try {
    out.Commit();
    FAIL() << "a write to /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  struct stat st {};
  ASSERT_EQ(stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(OutputFile, FailedWriteMakesCommitFail) {
  OutputFile out("/dev/full");
  const std::string block(1 << 16, 'x');  // larger than the stdio buffer
  EXPECT_THROW(out.Write(block), OutputError);
  EXPECT_THROW(out.Commit(), OutputError);
}

TEST(OutputFile, LiveOutputIsWrittenInPlace) {
  const std::string path = test::TmpPath("of_live.csv");
  std::remove(path.c_str());
  OutputFile::Options options;
  options.atomic = false;
  OutputFile out(path, options);
  EXPECT_FALSE(out.partial());
  out.Write("line\n");
  out.Flush();
  EXPECT_EQ(Slurp(path), "line\n");  // a follower sees it before the end
  out.Commit();
  EXPECT_EQ(Slurp(path), "line\n");
}

TEST(OutputFile, RefusesAnInputByInodeNotByName) {
  const std::string input = test::WriteTmpFile("of_input.obs", "precious rover log\n");
  const std::string hard = test::TmpPath("of_hard.obs");
  const std::string soft = test::TmpPath("of_soft.obs");
  std::remove(hard.c_str());
  std::remove(soft.c_str());
  ASSERT_EQ(link(input.c_str(), hard.c_str()), 0);
  ASSERT_EQ(symlink(input.c_str(), soft.c_str()), 0);
  const std::string dotted = std::filesystem::path(input).parent_path().string() + "/./" +
                             std::filesystem::path(input).filename().string();
  OutputFile::Options options;
  options.inputs = {"-", "tcp://127.0.0.1:1", input};
  for (const auto& name : {input, hard, soft, dotted}) {
    EXPECT_FALSE(OutputFile::CheckNotAnInput(name, {input}).empty()) << name;
    EXPECT_THROW(OutputFile(name, options), OutputError) << name;
  }
  EXPECT_EQ(Slurp(input), "precious rover log\n");
  EXPECT_TRUE(OutputFile::CheckNotAnInput(test::TmpPath("of_other.csv"), {input}).empty());
  EXPECT_TRUE(OutputFile::CheckNotAnInput("-", {input}).empty());
  // A serial:// input is its device path.
  EXPECT_FALSE(OutputFile::CheckNotAnInput(input, {"serial://" + input + "?baud=9600"}).empty());
  EXPECT_FALSE(OutputFile::CheckNotAnInput(input, {"serial://" + input}).empty());
}

TEST(OutputFile, SymlinkedOutputReplacesItsTarget) {
  const std::string target = test::WriteTmpFile("of_target.csv", "old\n");
  const std::string link_path = test::TmpPath("of_link.csv");
  std::remove(link_path.c_str());
  ASSERT_EQ(symlink(target.c_str(), link_path.c_str()), 0);
  OutputFile out(link_path);
  out.Write("new\n");
  out.Commit();
  EXPECT_EQ(Slurp(target), "new\n");
  struct stat st {};
  ASSERT_EQ(lstat(link_path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
}

TEST(OutputFile, DirectoryAndUncreatablePathsThrowNamingThePath) {
  try {
    OutputFile out(test::TmpPath(""));
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OutputFile("/nonexistent-dir/x.csv"), OutputError);
}

TEST(OutputFile, ReservedNameForWritersThatOpenByName) {
  const std::string path = test::TmpPath("of_reserved.obs");
  std::remove(path.c_str());
  OutputFile::Options options;
  options.open_stream = false;
  OutputFile out(path, options);
  EXPECT_EQ(out.stream(), nullptr);
  std::ofstream(out.write_path()) << "by name\n";
  EXPECT_FALSE(Exists(path));
  out.Commit();
  EXPECT_EQ(Slurp(path), "by name\n");
}

}  // namespace
}  // namespace dualheading::io
