// tests/io/npy_test.cpp — NPY reader/writer: round trips for every dtype and odd shapes, the exact
// header layout written, real files from ../shared, hand-crafted v2/v3 headers and one test per
// malformed-input error (each must name the file and the problem), and atomic writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace fs = std::filesystem;

namespace {

using lf::io::parse_npy;
using lf::io::read_npy;
using lf::io::read_npy_header;
using lf::io::serialize_npy;
using lf::io::write_npy;

/// NPY bytes with the given version and dict text (padded to 64 like numpy) followed by `data`.
std::string craft(int major, const std::string& dict, const std::string& data) {
  const size_t pre = major == 1 ? 10 : 12;
  std::string d = dict;
  size_t total = pre + d.size() + 1;
  d += std::string((64 - total % 64) % 64, ' ') + "\n";
  std::string out = std::string("\x93NUMPY", 6) + static_cast<char>(major) + '\0';
  for (size_t i = 0; i < pre - 8; ++i) out += static_cast<char>((d.size() >> (8 * i)) & 0xff);
  return out + d + data;
}

std::string f32_bytes(std::initializer_list<float> v) {
  std::string s;
  for (float x : v) s.append(reinterpret_cast<const char*>(&x), sizeof x);
  return s;
}

/// Asserts that fn throws lf::Error whose message contains every one of `parts`.
template <typename Fn>
void expect_error(Fn fn, std::initializer_list<const char*> parts) {
  try {
    fn();
    ADD_FAILURE() << "expected lf::Error";
  } catch (const lf::Error& e) {
    std::string m = e.what();
    for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "multi-line error: " << m;
  }
}

TEST(Npy, RoundTripsEveryDtypeBitExactly) {
  lf::test::TempDir dir;
  torch::manual_seed(0);
  std::vector<torch::Tensor> ts = {
      torch::randn({3, 4}, torch::kFloat32),
      torch::randn({2, 3, 5}, torch::kFloat64),
      torch::randint(-100000, 100000, {7}, torch::kInt32),
      torch::randint(-(int64_t{1} << 40), int64_t{1} << 40, {2, 2}, torch::kInt64),
      torch::randint(0, 256, {4, 1, 3}, torch::kUInt8),
      torch::randint(0, 2, {5, 2}, torch::kInt64).to(torch::kBool),
  };
  for (size_t i = 0; i < ts.size(); ++i) {
    std::string p = dir.file("a" + std::to_string(i) + ".npy");
    write_npy(p, ts[i]);
    auto r = read_npy(p);
    EXPECT_EQ(r.scalar_type(), ts[i].scalar_type()) << i;
    EXPECT_EQ(r.sizes(), ts[i].sizes()) << i;
    EXPECT_TRUE(torch::equal(r, ts[i])) << i;
  }
}

TEST(Npy, RoundTripsZeroDimEmptyAndNonContiguous) {
  auto scalar = torch::tensor(3.25, torch::kFloat64).reshape({});
  auto r0 = parse_npy(serialize_npy(scalar), "s");
  EXPECT_EQ(r0.dim(), 0);
  EXPECT_EQ(r0.item<double>(), 3.25);

  for (auto shape : {std::vector<int64_t>{0}, std::vector<int64_t>{0, 3}, std::vector<int64_t>{4, 0, 2}}) {
    auto e = torch::empty(shape, torch::kFloat32);
    auto r = parse_npy(serialize_npy(e), "e");
    EXPECT_EQ(r.sizes().vec(), shape);
    EXPECT_EQ(r.numel(), 0);
  }
  auto t = torch::arange(12, torch::kInt32).reshape({3, 4}).t();  // (4, 3) non-contiguous
  auto r = parse_npy(serialize_npy(t), "t");
  EXPECT_TRUE(torch::equal(r, t));
  EXPECT_EQ(r[0][1].item<int32_t>(), 4);
}

TEST(Npy, WrittenHeaderHasNumpyLayout) {
  std::string b = serialize_npy(torch::zeros({2, 3}, torch::kFloat32));
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 6), std::string("\x93NUMPY", 6));
  EXPECT_EQ(b[6], 1);
  EXPECT_EQ(b[7], 0);
  size_t hlen = static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
  size_t offset = 10 + hlen;
  EXPECT_EQ(offset % 64, 0u);
  EXPECT_EQ(b.size(), offset + 2 * 3 * 4);
  std::string dict = b.substr(10, hlen);
  EXPECT_EQ(dict.back(), '\n');
  const std::string expected = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
  EXPECT_EQ(dict.substr(0, expected.size()), expected);
  EXPECT_EQ(dict.find_first_not_of(' ', expected.size()), hlen - 1);  // only spaces, then '\n'

  // 1-d shapes need the trailing comma, 0-d is "()"; bool / uint8 use '|'.
  EXPECT_NE(serialize_npy(torch::zeros({5}, torch::kInt64)).find("'<i8', 'fortran_order': False, 'shape': (5,), }"),
            std::string::npos);
  EXPECT_NE(serialize_npy(torch::zeros({}, torch::kFloat64)).find("'shape': (), }"), std::string::npos);
  EXPECT_NE(serialize_npy(torch::zeros({1}, torch::kBool)).find("'descr': '|b1'"), std::string::npos);
  EXPECT_NE(serialize_npy(torch::zeros({1}, torch::kUInt8)).find("'descr': '|u1'"), std::string::npos);
}

TEST(NpyGolden, ReadsRealFilesFromShared) {
  LF_REQUIRE_SHARED();
  auto mean_path = lf::test::shared_path("golden/intergen-tiny/global_mean.npy");
  auto h = read_npy_header(mean_path);
  EXPECT_EQ(h.descr, "<f4");
  EXPECT_EQ(h.shape, std::vector<int64_t>{262});
  EXPECT_FALSE(h.fortran_order);
  EXPECT_EQ(h.major, 1);
  EXPECT_EQ(h.data_offset, 128u);
  auto mean = read_npy(mean_path, {262});
  EXPECT_EQ(mean.scalar_type(), torch::kFloat32);
  auto stats = read_npy(lf::test::shared_path("data/stats/interhuman_262/global_mean.npy"));
  EXPECT_TRUE(torch::equal(mean, stats));
  EXPECT_GT(mean.abs().sum().item<double>(), 0.0);

  auto betas = read_npy(lf::test::shared_path("golden/intergen-tiny/schedule_betas.npy"), {1000});
  EXPECT_EQ(betas.scalar_type(), torch::kFloat64);
  EXPECT_GT(betas.min().item<double>(), 0.0);
  EXPECT_LE(betas.max().item<double>(), 0.999);
  EXPECT_LT(betas[0].item<double>(), betas[999].item<double>());  // cosine schedule grows

  auto tok_path = lf::test::shared_path("golden/intergen-tiny/tokens.npy");
  auto tokens = read_npy(tok_path);
  EXPECT_EQ(tokens.scalar_type(), torch::kInt32);
  EXPECT_EQ(tokens.sizes(), (std::vector<int64_t>{123, 77}));
  EXPECT_EQ(tokens[0][0].item<int32_t>(), 49406);  // CLIP start-of-text
  expect_error([&] { read_npy(tok_path, {123, 76}); }, {"tokens.npy", "(123, 76)", "(123, 77)"});
}

TEST(Npy, ReadsVersion2And3Headers) {
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }";
  for (int major : {2, 3}) {
    std::string b = craft(major, dict, f32_bytes({1.5f, -2.f, 4.f}));
    auto t = parse_npy(b, "v.npy");
    EXPECT_EQ(t.sizes(), (std::vector<int64_t>{3}));
    EXPECT_EQ(t[1].item<float>(), -2.f);
    lf::test::TempDir dir;
    std::string p = dir.file("v.npy");
    lf::io::write_file_atomic(p, b);
    auto h = read_npy_header(p);
    EXPECT_EQ(h.major, major);
    EXPECT_EQ(h.shape, std::vector<int64_t>{3});
    EXPECT_EQ(h.data_offset % 64, 0u);
    EXPECT_TRUE(torch::equal(read_npy(p), t));
  }
  // Double-quoted keys and a missing trailing comma are still a valid Python dict literal.
  auto t = parse_npy(craft(1, "{\"descr\": \"<f4\", \"fortran_order\": False, \"shape\": (1, 2)}", f32_bytes({1, 2})),
                     "q.npy");
  EXPECT_EQ(t.sizes(), (std::vector<int64_t>{1, 2}));
}

TEST(Npy, RejectsMalformedInputNamingFileAndProblem) {
  const std::string data = f32_bytes({1, 2, 3, 4, 5, 6});
  auto dict = [](const std::string& descr, const std::string& fo, const std::string& shape) {
    return "{'descr': '" + descr + "', 'fortran_order': " + fo + ", 'shape': " + shape + ", }";
  };
  auto bad = [&](const std::string& bytes, std::initializer_list<const char*> parts) {
    expect_error([&] { parse_npy(bytes, "bad.npy"); }, parts);
  };
  bad(craft(1, dict("<f4", "True", "(2, 3)"), data), {"bad.npy", "Fortran"});
  bad(craft(1, dict(">f4", "False", "(2, 3)"), data), {"bad.npy", "big-endian", ">f4"});
  bad(craft(1, dict("<c8", "False", "(3,)"), data), {"bad.npy", "unsupported NPY dtype '<c8'"});
  bad(craft(1, dict("<f4", "False", "(2, 3)"), data.substr(0, 20)), {"bad.npy", "truncated NPY data", "24 bytes"});
  bad(craft(1, dict("<f4", "False", "(2, 3)"), data + "xy"), {"bad.npy", "2 extra"});
  bad("\x93NUMPX\x01\x00\x10\x00" + std::string(16, ' '), {"bad.npy", "bad magic"});
  bad("PK\x03\x04", {"bad.npy", "bad magic"});
  bad(craft(4, dict("<f4", "False", "(2, 3)"), data), {"bad.npy", "version 4.0"});
  bad(craft(1, "{'descr': '<f4', 'shape': (2, 3), }", data), {"bad.npy", "fortran_order", "missing"});
  bad(craft(1, dict("<f4", "Maybe", "(2, 3)"), data), {"bad.npy", "fortran_order 'Maybe'"});
  bad(craft(1, dict("<f4", "False", "(2, x)"), data), {"bad.npy", "malformed NPY shape"});
  bad(craft(1, dict("<f4", "False", "(2,, 3)"), data), {"bad.npy", "malformed NPY shape"});
  bad(craft(1, dict("<f4", "False", "(-2, 3)"), data), {"bad.npy", "malformed NPY shape"});
  bad(craft(1, dict("<f4", "False", "(4611686018427387904, 4)"), data), {"bad.npy", "too large"});
  bad(craft(1, "not a dict at all", data), {"bad.npy", "malformed NPY header"});
  // Header length pointing past the end of the file.
  std::string b = craft(1, dict("<f4", "False", "(2, 3)"), "");
  bad(b.substr(0, 40), {"bad.npy", "truncated NPY header"});
  bad(std::string("\x93NUMPY\x02\x00\x01", 9), {"bad.npy", "truncated NPY header"});
  // bool bytes must be 0 or 1.
  bad(craft(1, dict("|b1", "False", "(2,)"), std::string("\x01\x07", 2)), {"bad.npy", "byte 7"});
}

TEST(Npy, FileErrorsNameThePath) {
  lf::test::TempDir dir;
  std::string missing = dir.file("nope.npy");
  expect_error([&] { read_npy(missing); }, {"nope.npy", "cannot open"});
  expect_error([&] { read_npy_header(missing); }, {"nope.npy", "cannot open"});
  // A huge claimed v2 header length in a tiny file: error, no giant allocation.
  std::string p = dir.file("huge.npy");
  lf::io::write_file_atomic(p, std::string("\x93NUMPY\x02\x00\xff\xff\xff\xff{}", 14));
  expect_error([&] { read_npy_header(p); }, {"huge.npy", "truncated NPY header"});
  lf::io::write_file_atomic(p, "garbage-garbage");
  expect_error([&] { read_npy_header(p); }, {"huge.npy", "bad magic"});
  expect_error([&] { write_npy(dir.file("c.npy"), torch::zeros({2}, torch::kComplexFloat)); },
               {"c.npy", "unsupported tensor dtype"});
}

TEST(Npy, WritesAtomicallyAndLeavesNoPartialFiles) {
  lf::test::TempDir dir;
  auto entries = [&](const std::string& d) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  std::string p = dir.file("sub/x.npy");  // parent directory is created
  write_npy(p, torch::ones({4}));
  EXPECT_EQ(entries(dir.file("sub")), std::vector<std::string>{"x.npy"});  // the .tmp is gone
  EXPECT_TRUE(torch::equal(read_npy(p), torch::ones({4})));

  // Target path is an existing non-empty directory: the rename fails, the .tmp is removed.
  fs::create_directories(dir.file("sub/blocked.npy/inner"));
  expect_error([&] { write_npy(dir.file("sub/blocked.npy"), torch::ones({4})); }, {"blocked.npy"});
  EXPECT_EQ(entries(dir.file("sub")), (std::vector<std::string>{"blocked.npy", "x.npy"}));
  EXPECT_EQ(entries(dir.file("sub/blocked.npy")), std::vector<std::string>{"inner"});

  // Parent "directory" is a regular file: nothing can be written anywhere.
  expect_error([&] { write_npy(dir.file("sub/x.npy/y.npy"), torch::ones({4})); }, {"y.npy", "cannot open"});
  EXPECT_EQ(entries(dir.file("sub")), (std::vector<std::string>{"blocked.npy", "x.npy"}));
  EXPECT_TRUE(torch::equal(read_npy(p), torch::ones({4})));  // the earlier file is untouched
}

}  // namespace
