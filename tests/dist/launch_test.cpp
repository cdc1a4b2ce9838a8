// tests/dist/launch_test.cpp — the torchrun / Slurm environment (lf/dist/launch.h): what each
// launcher's variables give, the first host of a Slurm node list, and one clear error per
// malformed or inconsistent variable; shard_range's split of n items.
#include <gtest/gtest.h>

#include <map>

#include "lf/core/error.h"
#include "lf/dist/group.h"
#include "lf/dist/launch.h"

namespace lf::dist {
namespace {

LaunchEnv read(const std::map<std::string, std::string>& vars) {
  return read_launch_env([&](const std::string& k) -> std::optional<std::string> {
    auto it = vars.find(k);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  });
}

std::string error_of(const std::map<std::string, std::string>& vars) {
  try {
    read(vars);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(LaunchEnv, NoVariablesIsOneProcess) {
  const auto e = read({});
  EXPECT_EQ(e.world_size, 1);
  EXPECT_EQ(e.rank, 0);
  EXPECT_FALSE(e.distributed());
  EXPECT_EQ(e.source, "none");
  EXPECT_EQ(place_device("cuda", e), "cuda");
}

TEST(LaunchEnv, TorchrunVariables) {
  const auto e = read({{"RANK", "3"}, {"WORLD_SIZE", "4"}, {"LOCAL_RANK", "1"}, {"MASTER_ADDR", "node7"},
                       {"MASTER_PORT", "29611"}, {"LF_DIST_BACKEND", "gloo"}, {"LF_DIST_TIMEOUT_S", "30"},
                       {"SLURM_PROCID", "0"}, {"SLURM_NTASKS", "9"}});  // torchrun's win over Slurm's
  EXPECT_EQ(e.source, "torchrun");
  EXPECT_EQ(e.rank, 3);
  EXPECT_EQ(e.world_size, 4);
  EXPECT_EQ(e.local_rank, 1);
  EXPECT_EQ(e.master_addr, "node7");
  EXPECT_EQ(e.master_port, 29611);
  EXPECT_EQ(e.backend, "gloo");
  EXPECT_DOUBLE_EQ(e.timeout_s, 30);
  EXPECT_EQ(place_device("cuda", e), "cuda:1");
  EXPECT_EQ(place_device("cuda:0", e), "cuda:0");
  EXPECT_EQ(place_device("cpu", e), "cpu");
  EXPECT_EQ(e.describe(), "rank 3 of 4 (torchrun, node7:29611, gloo)");
}

TEST(LaunchEnv, SlurmVariables) {
  auto e = read({{"SLURM_PROCID", "5"}, {"SLURM_NTASKS", "8"}, {"SLURM_LOCALID", "1"},
                 {"SLURM_JOB_NODELIST", "gpu[03-04],cpu1"}});
  EXPECT_EQ(e.source, "slurm");
  EXPECT_EQ(e.rank, 5);
  EXPECT_EQ(e.world_size, 8);
  EXPECT_EQ(e.local_rank, 1);
  EXPECT_EQ(e.master_addr, "gpu03");
  EXPECT_EQ(e.master_port, kDefaultMasterPort);
  e = read({{"SLURM_PROCID", "0"}, {"SLURM_NTASKS", "2"}, {"SLURM_LAUNCH_NODE_IPADDR", "10.0.0.5"},
            {"SLURM_JOB_NODELIST", "a,b"}});
  EXPECT_EQ(e.master_addr, "10.0.0.5");
  EXPECT_EQ(first_slurm_host("a,b"), "a");
  EXPECT_EQ(first_slurm_host("node[9,11-12]x"), "node9x");
  EXPECT_EQ(first_slurm_host("solo"), "solo");
}

TEST(LaunchEnv, MalformedVariablesNameTheVariable) {
  EXPECT_NE(error_of({{"RANK", "0"}}).find("WORLD_SIZE"), std::string::npos);
  EXPECT_NE(error_of({{"RANK", "2"}, {"WORLD_SIZE", "2"}, {"MASTER_ADDR", "h"}}).find("RANK=2"), std::string::npos);
  EXPECT_NE(error_of({{"RANK", "x"}, {"WORLD_SIZE", "2"}, {"MASTER_ADDR", "h"}}).find("RANK=x"), std::string::npos);
  EXPECT_NE(error_of({{"RANK", "0"}, {"WORLD_SIZE", "0"}}).find("WORLD_SIZE=0"), std::string::npos);
  EXPECT_NE(error_of({{"RANK", "0"}, {"WORLD_SIZE", "2"}}).find("MASTER_ADDR"), std::string::npos);
  EXPECT_NE(error_of({{"RANK", "0"}, {"WORLD_SIZE", "2"}, {"MASTER_ADDR", "h"}, {"MASTER_PORT", "70000"}})
                .find("MASTER_PORT=70000"), std::string::npos);
  EXPECT_NE(error_of({{"LF_DIST_BACKEND", "mpi"}}).find("LF_DIST_BACKEND=mpi"), std::string::npos);
  EXPECT_NE(error_of({{"LF_DIST_TIMEOUT_S", "-1"}}).find("LF_DIST_TIMEOUT_S=-1"), std::string::npos);
  EXPECT_NE(error_of({{"SLURM_PROCID", "0"}, {"SLURM_NTASKS", "2"}, {"SLURM_JOB_NODELIST", "n[1-2"}})
                .find("SLURM_JOB_NODELIST"), std::string::npos);
}

TEST(ShardRange, CoversEveryItemOnceInBalancedContiguousBlocks) {
  for (int64_t n : {0, 1, 5, 64, 97})
    for (int size : {1, 2, 3, 8}) {
      int64_t next = 0, least = n, most = 0;
      for (int r = 0; r < size; ++r) {
        const auto [a, b] = shard_range(n, r, size);
        EXPECT_EQ(a, next) << n << " items, rank " << r << " of " << size;
        next = b;
        least = std::min(least, b - a);
        most = std::max(most, b - a);
      }
      EXPECT_EQ(next, n);
      EXPECT_LE(most - least, 1);
    }
}

}  // namespace
}  // namespace lf::dist
