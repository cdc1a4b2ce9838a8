// tests/io/archive_test.cpp — gzip (lf/io/gzip.h) and tar (lf/io/tar.h) reading: round trips through
// zlib's own writer and a hand-made ustar archive, the errors of damaged input, and the real
// compressed files of ../shared/data (a Bandai-Namco .bvh.gz, the SBU .tar.gz).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <string>

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"
#include "lf/io/bvh.h"
#include "lf/io/gzip.h"
#include "lf/io/tar.h"
#include "tests/support/testing.h"

namespace {

using lf::test::TempDir;

/// Writes `text` gzip-compressed with zlib's gzwrite.
void write_gz(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(f), Z_OK);
}

/// One ustar member (header + data padded to 512 bytes).
std::string tar_member(const std::string& name, const std::string& data, char type = '0') {
  std::string h(512, '\0');
  name.copy(&h[0], name.size());
  std::snprintf(&h[100], 8, "%07o", 0644);
  std::snprintf(&h[124], 12, "%011lo", static_cast<unsigned long>(data.size()));
  h[156] = type;
  std::string("ustar\0" "00", 8).copy(&h[257], 8);
  std::string(8, ' ').copy(&h[148], 8);
  unsigned sum = 0;
  for (unsigned char c : h) sum += c;
  std::snprintf(&h[148], 8, "%06o", sum);
  std::string padded = data;
  padded.resize((data.size() + 511) / 512 * 512, '\0');
  return h + padded;
}

std::string expect_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const lf::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no lf::Error";
  return "";
}

TEST(Gzip, RoundTripThroughZlibAndPlainFilesPassThrough) {
  TempDir d;
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "line " + std::to_string(i) + "\n";
  write_gz(d.file("a.txt.gz"), text);
  const auto raw = lf::io::read_file(d.file("a.txt.gz"));
  EXPECT_TRUE(lf::io::is_gzip(raw));
  EXPECT_LT(raw.size(), text.size() / 3);
  EXPECT_EQ(lf::io::read_file_maybe_gzip(d.file("a.txt.gz")), text);
  lf::io::write_file_atomic(d.file("plain.txt"), text);
  EXPECT_EQ(lf::io::read_file_maybe_gzip(d.file("plain.txt")), text);
  // Two members concatenated (what `cat a.gz b.gz` makes) decompress to both texts.
  EXPECT_EQ(lf::io::gunzip(raw + raw, "twice"), text + text);
}

TEST(Gzip, DamagedDataIsOneErrorNamingTheFile) {
  TempDir d;
  std::string text;
  for (int i = 0; i < 20000; ++i) text += std::to_string(i * 7919 % 10007) + ",";
  write_gz(d.file("a.gz"), text);
  const auto raw = lf::io::read_file(d.file("a.gz"));
  auto msg = expect_error([&] { lf::io::gunzip(raw.substr(0, raw.size() / 2), "half.gz"); });
  EXPECT_NE(msg.find("half.gz: corrupt or truncated gzip data"), std::string::npos) << msg;
  auto flipped = raw;
  flipped[raw.size() / 2] ^= 0x55;
  msg = expect_error([&] { lf::io::gunzip(flipped, "flipped.gz"); });
  EXPECT_NE(msg.find("flipped.gz: corrupt"), std::string::npos) << msg;
  msg = expect_error([&] { lf::io::gunzip(raw + "junk", "junk.gz"); });
  EXPECT_NE(msg.find("trailing garbage"), std::string::npos) << msg;
  msg = expect_error([&] { lf::io::gunzip("plain", "p.txt"); });
  EXPECT_NE(msg.find("p.txt: not gzip data"), std::string::npos) << msg;
}

TEST(Tar, MembersOfAHandMadeArchiveAndItsErrors) {
  const std::string tar = tar_member("dir/", "", '5') + tar_member("dir/a.txt", "hello") +
                          tar_member("dir/b.txt", std::string(700, 'b')) + std::string(1024, '\0');
  auto m = lf::io::read_tar(tar, "t.tar");
  ASSERT_EQ(m.size(), 2u);  // the directory member is skipped
  EXPECT_EQ(m[0].path, "dir/a.txt");
  EXPECT_EQ(m[0].content, "hello");
  EXPECT_EQ(m[1].content, std::string(700, 'b'));
  auto bad = tar;
  bad[512 + 10] ^= 1;  // a name byte of member 1 without fixing its checksum
  auto msg = expect_error([&] { lf::io::read_tar(bad, "bad.tar"); });
  EXPECT_NE(msg.find("bad.tar: tar member 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("checksum"), std::string::npos) << msg;
  msg = expect_error([&] { lf::io::read_tar(tar.substr(0, 512 * 4), "cut.tar"); });
  EXPECT_NE(msg.find("cut.tar: tar member 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  msg = expect_error([&] { lf::io::read_tar(tar.substr(0, 512 * 6), "noend.tar"); });  // whole members, no end marker
  EXPECT_NE(msg.find("end-of-archive"), std::string::npos) << msg;
}

TEST(Gzip, RealCompressedMocapReads) {
  const auto bn = lf::test::shared_path("data/single_person/bandai_namco/dataset-1/dataset-1_walk_normal_001.bvh.gz");
  auto b = lf::io::read_bvh(bn);
  EXPECT_EQ(b.frames, 195);  // "Frames: 195" of the decompressed header
  EXPECT_NEAR(b.frame_time, 1.0 / 30.0, 1e-6);
  EXPECT_GE(b.find_joint("Toes_R"), 0);
  const auto sbu = lf::test::shared_path("data/two_person/sbu_kinect_interaction/sbu_skeleton_pos.tar.gz");
  auto members = lf::io::read_tar(lf::io::read_file_maybe_gzip(sbu), sbu);
  int64_t skeletons = 0;
  for (const auto& e : members) skeletons += e.path.find("skeleton_pos.txt") != std::string::npos;
  EXPECT_EQ(skeletons, 282);
}

}  // namespace
