// Tests of io/sha256.h against the FIPS 180-4 / NIST example digests, in one
// piece and fed in uneven pieces, and of the file digest.
#include "dualheading/io/sha256.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "test_paths.h"

namespace dualheading::io {
namespace {

std::string Digest(const std::string& bytes) {
  Sha256 sha;
  sha.Update(bytes);
  return sha.HexDigest();
}

TEST(Sha256, NistExamples) {
  EXPECT_EQ(Digest(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Digest("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 448 bits: the padding needs a second block.
  EXPECT_EQ(Digest("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Digest(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesGiveTheSameDigestAsOneUpdate) {
  std::string text;
  for (int i = 0; i < 300; ++i) text += static_cast<char>('A' + i % 53);
  Sha256 sha;
  for (std::size_t done = 0, step = 1; done < text.size(); done += step, step = step * 2 % 71 + 1)
    sha.Update(text.substr(done, step));
  EXPECT_EQ(sha.HexDigest(), Digest(text));
}

TEST(Sha256, OfFileMatchesTheBytesAndSaysWhenItCannotRead) {
  const std::string path = test::TmpPath("sha256_input.bin");
  std::string bytes(3 << 20, '\0');  // more than one 1 MiB read
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7 % 251);
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(Sha256OfFile(path), Digest(bytes));
  EXPECT_FALSE(Sha256OfFile(test::TmpPath("no_such_file.bin")));
}

}  // namespace
}  // namespace dualheading::io
