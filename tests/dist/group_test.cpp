// tests/dist/group_test.cpp — lf::dist::Group over real c10d Gloo process groups: two ranks (two
// threads of this process, each with its own TCPStore client and ProcessGroupGloo) on loopback
// sum, broadcast and gather tensors and strings, turn one rank's failure into the same error on
// both, and all-reduce gradients in several buckets to the element-wise sum. A world of one
// returns its inputs. Skipped when the build has no Gloo.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <functional>
#include <thread>

#include "lf/core/error.h"
#include "lf/dist/group.h"

namespace lf::dist {
namespace {

/// A TCP port that was free a moment ago (bound to port 0, then released).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    ADD_FAILURE() << "no free port";
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

/// Runs body(group) on `world` ranks, one thread each; returns the first failure message.
void run_ranks(int world, const std::function<void(Group&)>& body) {
  const int port = free_port();
  std::vector<std::thread> threads;
  std::vector<std::string> errors(static_cast<size_t>(world));
  for (int r = 0; r < world; ++r)
    threads.emplace_back([&, r] {
      try {
        LaunchEnv e;
        e.rank = r;
        e.world_size = world;
        e.local_rank = r;
        e.master_port = port;
        e.backend = "gloo";
        e.timeout_s = 60;
        e.source = "test";
        auto g = Group::join(e, torch::kCPU);
        body(*g);
      } catch (const std::exception& ex) {
        errors[static_cast<size_t>(r)] = ex.what();
      }
    });
  for (auto& t : threads) t.join();
  for (int r = 0; r < world; ++r) EXPECT_EQ(errors[static_cast<size_t>(r)], "") << "rank " << r;
}

class GlooGroup : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!backend_available("gloo")) GTEST_SKIP() << "this libtorch build has no c10d Gloo";
  }
};

TEST(Group, WorldOfOneReturnsItsInputs) {
  auto g = Group::single();
  EXPECT_EQ(g->size(), 1);
  EXPECT_EQ(g->backend(), "none");
  std::vector<torch::Tensor> t{torch::arange(3.0)};
  g->all_reduce_sum(t);
  EXPECT_TRUE(torch::equal(t[0], torch::arange(3.0)));
  EXPECT_EQ(g->all_reduce_sum(std::vector<double>{2.5}), std::vector<double>{2.5});
  EXPECT_EQ(g->all_gather(std::string("x")), std::vector<std::string>{"x"});
  EXPECT_THROW(g->check_all(false, "broken"), Error);
  EXPECT_EQ(shard_range(10, 0, 1), std::make_pair(int64_t{0}, int64_t{10}));
}

TEST_F(GlooGroup, SumsBroadcastsAndGathersAcrossTwoRanks) {
  run_ranks(2, [](Group& g) {
    EXPECT_EQ(g.backend(), "gloo");
    const double r = g.rank();
    std::vector<torch::Tensor> t{torch::full({2, 3}, r + 1, torch::kFloat64), torch::full({4}, 10 * (r + 1))};
    g.all_reduce_sum(t);
    EXPECT_TRUE(torch::allclose(t[0], torch::full({2, 3}, 3.0, torch::kFloat64)));
    EXPECT_TRUE(torch::allclose(t[1], torch::full({4}, 30.0)));
    EXPECT_EQ(g.all_reduce_sum(std::vector<double>{r, 1.0}), (std::vector<double>{1.0, 2.0}));
    std::vector<torch::Tensor> b{torch::full({3}, r == 0 ? 7.0 : -1.0)};
    g.broadcast(b, 0);
    EXPECT_TRUE(torch::equal(b[0], torch::full({3}, 7.0)));
    // Rank r sends r + 1 rows of width 2: rows may differ between ranks.
    auto mine = torch::arange(2 * (g.rank() + 1), torch::kFloat32).view({g.rank() + 1, 2}) + 100 * r;
    auto all = g.all_gather(mine);
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].sizes(), (std::vector<int64_t>{1, 2}));
    EXPECT_EQ(all[1].sizes(), (std::vector<int64_t>{2, 2}));
    EXPECT_FLOAT_EQ(all[1][1][1].item<float>(), 103.f);
    const auto words = g.all_gather(g.rank() == 0 ? std::string("leader") : std::string(""));
    EXPECT_EQ(words, (std::vector<std::string>{"leader", ""}));
    g.barrier();
  });
}

TEST_F(GlooGroup, OneRanksFailureIsTheSameErrorOnEveryRank) {
  run_ranks(2, [](Group& g) {
    try {
      g.check_all(g.rank() != 1, "item 3: no such file");
      ADD_FAILURE() << "rank " << g.rank() << " did not throw";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("item 3: no such file"), std::string::npos) << e.what();
      if (g.rank() == 0) {
        EXPECT_NE(std::string(e.what()).find("rank 1"), std::string::npos) << e.what();
      }
    }
    g.check_all(true);  // both still talk afterwards
  });
}

TEST_F(GlooGroup, GradientsAreSummedInSeveralBuckets) {
  run_ranks(2, [](Group& g) {
    std::vector<torch::Tensor> params;
    for (int64_t n : {5, 300, 7, 1000}) {
      auto p = torch::zeros({n}, torch::requires_grad());
      p.mutable_grad() = torch::arange(n, torch::kFloat32) * (g.rank() + 1);
      params.push_back(p);
    }
    params.push_back(torch::zeros({3}, torch::requires_grad()));  // no gradient: skipped
    all_reduce_gradients(g, params, /*bucket_bytes=*/1200);        // 4-byte floats: 3 buckets
    for (size_t i = 0; i + 1 < params.size(); ++i)
      EXPECT_TRUE(torch::allclose(params[i].grad(), torch::arange(params[i].numel(), torch::kFloat32) * 3))
          << "parameter " << i;
    EXPECT_FALSE(params.back().grad().defined());
  });
}

// The NCCL path to the extent one GPU allows: a real ProcessGroupNCCL of one rank
// on cuda:0 sums, broadcasts and gathers CUDA tensors in place. Skipped without CUDA or NCCL.
TEST(NcclGroup, WorldOfOneOnCudaRunsEveryCollective) {
  if (!backend_available("nccl") || !torch::cuda::is_available()) GTEST_SKIP() << "no CUDA device or no NCCL";
  LaunchEnv e;
  e.master_port = free_port();
  e.backend = "nccl";
  e.timeout_s = 60;
  auto g = Group::join(e, torch::Device("cuda:0"), /*force=*/true);
  EXPECT_EQ(g->backend(), "nccl");
  std::vector<torch::Tensor> t{torch::arange(4.0, torch::TensorOptions().device(torch::kCUDA))};
  g->all_reduce_sum(t);
  EXPECT_TRUE(t[0].is_cuda());
  EXPECT_TRUE(torch::equal(t[0].cpu(), torch::arange(4.0)));
  g->broadcast(t, 0);
  auto all = g->all_gather(torch::ones({2, 3}, torch::TensorOptions().device(torch::kCUDA)));
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].sizes(), (std::vector<int64_t>{2, 3}));
  auto p = torch::zeros({5}, torch::TensorOptions().device(torch::kCUDA).requires_grad(true));
  p.mutable_grad() = torch::full({5}, 2.0, torch::TensorOptions().device(torch::kCUDA));
  all_reduce_gradients(*g, {p});
  EXPECT_TRUE(torch::equal(p.grad().cpu(), torch::full({5}, 2.0)));
  g->check_all(true);
}

}  // namespace
}  // namespace lf::dist
