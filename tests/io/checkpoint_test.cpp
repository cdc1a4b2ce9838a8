// Tensor archives (lf/io/checkpoint.h) and scripts/convert_intergen.py: C++ round trip, the
// Python converter's output, loading by name with missing / unexpected / wrongly-shaped reports,
// and the released 346-key InterGen layout loading into the full-size lf::model::InterGen.
#include <sys/wait.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "lf/core/error.h"
#include "lf/io/checkpoint.h"
#include "lf/model/intergen.h"
#include "tests/support/testing.h"

namespace {

using lf::io::TensorMap;

constexpr int kConverterUserError = 2;

/// Runs scripts/convert_intergen.py with `args`; returns its exit status.
int run_converter(const std::string& args, const std::string& log) {
  const std::string cmd = std::string(LF_PYTHON) + " " + lf::test::source_path("scripts/convert_intergen.py") + " " +
                          args + " >" + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

bool python_has_torch() {
  return std::system((std::string(LF_PYTHON) + " -c 'import torch' >/dev/null 2>&1").c_str()) == 0;
}

struct Checkpoint : lf::test::SeedingFixture {};

TEST_F(Checkpoint, CppArchiveRoundTripKeepsOrderValuesAndMeta) {
  lf::test::TempDir dir;
  auto base = torch::randn({4, 6});
  TensorMap in = {{"z.last_name_first", torch::randn({3})},
                  {"a.view", base.t()},  // non-contiguous
                  {"m.ints", torch::arange(10, torch::kLong)},
                  {"m.double", torch::randn({2, 2}, torch::kDouble)},
                  {"m.empty", torch::empty({0, 5})}};
  lf::io::save_tensor_archive(dir.file("a.pt"), in, R"({"k": 1})");
  auto out = lf::io::load_tensor_archive(dir.file("a.pt"));
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].first, in[i].first);
    EXPECT_EQ(out[i].second.scalar_type(), in[i].second.scalar_type()) << in[i].first;
    EXPECT_TRUE(out[i].second.equal(in[i].second)) << in[i].first;
  }
  EXPECT_EQ(lf::io::load_tensor_archive_meta(dir.file("a.pt")), R"({"k": 1})");
  EXPECT_THROW(lf::io::save_tensor_archive(dir.file("b.pt"), {{"x", torch::ones(1)}, {"x", torch::ones(1)}}, ""),
               lf::Error);
}

// The metadata as JSON: lf's is parsed; another tool's (not JSON) is null, so a caller reads
// "nothing embedded"; JSON that does not parse is a damaged archive, one error naming the file.
TEST_F(Checkpoint, MetadataReadsAsJsonNullOrOneErrorWhenDamaged) {
  lf::test::TempDir dir;
  const TensorMap one = {{"x", torch::ones(1)}};
  lf::io::save_tensor_archive(dir.file("lf.pt"), one, R"({"k": 1})");
  lf::io::save_tensor_archive(dir.file("other.pt"), one, "converted by another tool");
  lf::io::save_tensor_archive(dir.file("none.pt"), one, "");
  lf::io::save_tensor_archive(dir.file("bad.pt"), one, R"({"k": )");
  EXPECT_EQ(lf::io::load_tensor_archive_json(dir.file("lf.pt")).at("k").as_int(), 1);
  EXPECT_TRUE(lf::io::load_tensor_archive_json(dir.file("other.pt")).is_null());
  EXPECT_TRUE(lf::io::load_tensor_archive_json(dir.file("none.pt")).is_null());
  try {
    lf::io::load_tensor_archive_json(dir.file("bad.pt"));
    FAIL() << "no throw";
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.pt: the archive's metadata is not valid JSON"), std::string::npos)
        << e.what();
  }
}

TEST_F(Checkpoint, BadArchivesAreClearErrors) {
  lf::test::TempDir dir;
  try {
    lf::io::load_tensor_archive(dir.file("missing.pt"));
    FAIL() << "no throw";
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pt"), std::string::npos) << e.what();
  }
  std::ofstream(dir.file("junk.pt")) << "not a zip archive";
  EXPECT_THROW(lf::io::load_tensor_archive(dir.file("junk.pt")), lf::Error);
}

TEST_F(Checkpoint, LoadStateDictReportsEveryProblemByName) {
  torch::nn::Sequential m(torch::nn::Linear(3, 4), torch::nn::BatchNorm1d(4));
  auto sd = lf::io::module_state(*m);  // 0.weight 0.bias 1.weight 1.bias + 1.running_mean ...
  TensorMap bad;
  for (auto& [name, t] : sd) {
    if (name == "0.bias") continue;                                       // missing
    if (name == "1.weight") bad.emplace_back(name, torch::zeros({5}));    // wrong shape
    else bad.emplace_back(name, torch::full_like(t, 7));
  }
  bad.emplace_back("2.weight", torch::zeros({1}));                        // unexpected
  auto report = lf::io::load_state_dict(*m, bad, /*strict=*/false);
  EXPECT_EQ(report.missing, std::vector<std::string>{"0.bias"});
  EXPECT_EQ(report.unexpected, std::vector<std::string>{"2.weight"});
  ASSERT_EQ(report.mismatched.size(), 1u);
  EXPECT_NE(report.mismatched[0].find("1.weight"), std::string::npos);
  EXPECT_NE(report.mismatched[0].find("(5)"), std::string::npos);
  EXPECT_FALSE(report.ok());
  EXPECT_TRUE(m->named_parameters()["0.weight"].eq(7).all().item<bool>());  // non-strict loads the rest
  EXPECT_TRUE(m->named_buffers()["1.running_var"].eq(7).all().item<bool>());

  torch::nn::Sequential fresh(torch::nn::Linear(3, 4), torch::nn::BatchNorm1d(4));
  const auto fresh_before = fresh->named_parameters()["0.weight"].clone();
  try {
    lf::io::load_state_dict(*fresh, bad, /*strict=*/true);
    FAIL() << "strict load did not throw";
  } catch (const lf::Error& e) {
    const std::string msg = e.what();
    for (const char* name : {"0.bias", "2.weight", "1.weight"}) EXPECT_NE(msg.find(name), std::string::npos) << msg;
  }
  EXPECT_TRUE(fresh->named_parameters()["0.weight"].equal(fresh_before));  // strict failure changes nothing
}

TEST_F(Checkpoint, ConverterStripsPrefixKeepsOrderAndUnsharesPe) {
  if (!python_has_torch()) GTEST_SKIP() << LF_PYTHON << " cannot import torch";
  lf::test::TempDir dir;
  std::ofstream(dir.file("keys.txt")) << "model.b.pe\t[6, 4]\ttorch.float32\n"
                                         "model.a.pe\t[6, 4]\ttorch.float32\n"
                                         "model.steps\t[3]\ttorch.int64\n"
                                         "model.scalar\t[]\ttorch.float32\n";
  ASSERT_EQ(run_converter("--random-from-keys " + dir.file("keys.txt") + " " + dir.file("r.ckpt"), dir.file("log")), 0)
      << slurp(dir.file("log"));
  ASSERT_EQ(run_converter(dir.file("r.ckpt") + " " + dir.file("r.pt"), dir.file("log")), 0) << slurp(dir.file("log"));
  auto sd = lf::io::load_tensor_archive(dir.file("r.pt"));
  ASSERT_EQ(sd.size(), 4u);
  EXPECT_EQ(sd[0].first, "b.pe");
  EXPECT_EQ(sd[1].first, "a.pe");
  EXPECT_EQ(sd[2].first, "steps");
  EXPECT_EQ(sd[3].first, "scalar");
  EXPECT_EQ(sd[0].second.sizes(), (std::vector<int64_t>{6, 4}));
  EXPECT_EQ(sd[2].second.scalar_type(), torch::kLong);
  EXPECT_EQ(sd[3].second.dim(), 0);
  EXPECT_NE(sd[0].second.data_ptr(), sd[1].second.data_ptr());
  EXPECT_GT(sd[0].second.std().item<double>(), 0.0);  // random, not empty
  const std::string meta = lf::io::load_tensor_archive_meta(dir.file("r.pt"));
  EXPECT_NE(meta.find("\"num_tensors\": 4"), std::string::npos) << meta;
  EXPECT_NE(meta.find("r.ckpt"), std::string::npos) << meta;
}

TEST_F(Checkpoint, ConverterRejectsBadInputWithOneLineAndExitCode) {
  if (!python_has_torch()) GTEST_SKIP() << LF_PYTHON << " cannot import torch";
  lf::test::TempDir dir;
  EXPECT_EQ(run_converter(dir.file("none.ckpt") + " " + dir.file("o.pt"), dir.file("log")), kConverterUserError);
  EXPECT_NE(slurp(dir.file("log")).find("none.ckpt: no such checkpoint file"), std::string::npos);
  std::ofstream(dir.file("junk.ckpt")) << "junk";
  EXPECT_EQ(run_converter(dir.file("junk.ckpt") + " " + dir.file("o.pt"), dir.file("log")), kConverterUserError);
  std::ofstream(dir.file("bad.txt")) << "model.x\t[2, x]\ttorch.float32\n";
  EXPECT_EQ(run_converter("--random-from-keys " + dir.file("bad.txt") + " " + dir.file("o.ckpt"), dir.file("log")),
            kConverterUserError);
  EXPECT_NE(slurp(dir.file("log")).find("bad.txt:1"), std::string::npos) << slurp(dir.file("log"));
  EXPECT_FALSE(std::ifstream(dir.file("o.pt")).good());  // nothing half-written
}

TEST_F(Checkpoint, ReleasedKeyListLoadsIntoFullSizeInterGen) {
  if (!python_has_torch()) GTEST_SKIP() << LF_PYTHON << " cannot import torch";
  lf::test::TempDir dir;
  const std::string keys = lf::test::source_path("tests/data/intergen_released_keys.txt");
  ASSERT_EQ(run_converter("--random-from-keys " + keys + " " + dir.file("full.ckpt"), dir.file("log")), 0)
      << slurp(dir.file("log"));
  ASSERT_EQ(run_converter(dir.file("full.ckpt") + " " + dir.file("full.pt"), dir.file("log")), 0)
      << slurp(dir.file("log"));
  std::remove(dir.file("full.ckpt").c_str());
  auto sd = lf::io::load_tensor_archive(dir.file("full.pt"));
  std::remove(dir.file("full.pt").c_str());
  ASSERT_EQ(sd.size(), 346u);

  lf::model::InterGen model(lf::model::ModelConfig::released());
  auto report = lf::io::load_state_dict(*model, sd, /*strict=*/true);
  EXPECT_TRUE(report.ok()) << report.describe();
  EXPECT_EQ(report.loaded, 346);
  // spot-check values landed by name
  for (const char* name : {"decoder.net.blocks.7.ffn.linear2.weight", "token_embedding.weight", "clip_ln.bias"}) {
    auto it = std::find_if(sd.begin(), sd.end(), [&](const auto& kv) { return kv.first == name; });
    ASSERT_NE(it, sd.end()) << name;
    auto params = model->named_parameters();
    EXPECT_TRUE(params[name].equal(it->second)) << name;
  }
  int64_t count = 0;
  for (const auto& p : model->parameters()) count += p.numel();
  EXPECT_EQ(count, 305442310);  // spec §2.1: all parameters
}

}  // namespace
