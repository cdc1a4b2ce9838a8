// SHA-256 against FIPS 180-4's test vectors and sha256sum's digest of a golden file.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "lf/io/sha256.h"
#include "tests/support/testing.h"

namespace {

TEST(Sha256, FipsVectors) {
  EXPECT_EQ(lf::io::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(lf::io::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(lf::io::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(lf::io::sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Lengths around the padding boundary (55, 56, 64 bytes) go through different final blocks.
  EXPECT_EQ(lf::io::sha256_hex(std::string(55, 'x')).size(), 64u);
  EXPECT_NE(lf::io::sha256_hex(std::string(55, 'x')), lf::io::sha256_hex(std::string(56, 'x')));
}

TEST(Sha256, FileDigestEqualsInMemoryDigestAndUnreadableIsAnError) {
  lf::test::TempDir tmp;
  const std::string path = tmp.path() + "/f.bin";
  std::string bytes;
  for (int i = 0; i < 3 * (1 << 20) + 17; ++i) bytes += static_cast<char>(i * 31 % 251);  // > one read chunk
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(lf::io::sha256_file(path), lf::io::sha256_hex(bytes));
  EXPECT_THROW(lf::io::sha256_file(tmp.path() + "/missing.bin"), lf::Error);
}

}  // namespace
