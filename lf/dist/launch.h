// lf/dist/launch.h — where this process sits in a torch.distributed job: its rank, the world size,
// its local rank and the rendezvous address, read from the environment the way PyTorch jobs are
// launched (torchrun / torch.distributed.run: RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR,
// MASTER_PORT; Slurm's srun: SLURM_PROCID, SLURM_NTASKS, SLURM_LOCALID, SLURM_LAUNCH_NODE_IPADDR
// or the first host of SLURM_JOB_NODELIST), plus lf's LF_DIST_BACKEND and LF_DIST_TIMEOUT_S.
// This is the one place those variables are read and validated (docs/distributed.md); a process
// with none of them is a world of one and needs no launcher.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace lf::dist {

inline constexpr int kDefaultMasterPort = 29500;      ///< torchrun's default
inline constexpr double kDefaultTimeoutS = 600;       ///< collectives and the rendezvous

struct LaunchEnv {
  int rank = 0;
  int world_size = 1;
  int local_rank = 0;
  std::string master_addr = "127.0.0.1";
  int master_port = kDefaultMasterPort;
  std::string backend = "auto";   ///< auto (NCCL for CUDA devices, else Gloo) | gloo | nccl
  double timeout_s = kDefaultTimeoutS;
  std::string source = "none";    ///< "torchrun", "slurm" or "none" (a single process)

  bool distributed() const { return world_size > 1; }
  /// "rank 1 of 2 (torchrun, 127.0.0.1:29500, gloo)".
  std::string describe() const;
};

/// Looks a variable up (nullopt = unset); std::getenv in the programs, a map in tests.
using EnvLookup = std::function<std::optional<std::string>(const std::string&)>;

/// The process's place in the job. torchrun's variables win over Slurm's. lf::Error naming the
/// variable, its value and what was expected for anything malformed or inconsistent (a rank
/// outside [0, WORLD_SIZE), a port outside 1..65535, RANK without WORLD_SIZE, ...).
LaunchEnv read_launch_env(const EnvLookup& env);
/// read_launch_env over the process environment.
LaunchEnv read_launch_env();

/// The first host of a Slurm node list: "node[03-05,9]" -> "node03", "a,b" -> "a".
std::string first_slurm_host(const std::string& nodelist);

/// "cuda" -> "cuda:<local_rank>" in a distributed job (each rank its own GPU); anything else as
/// given ("cpu", "cuda:1").
std::string place_device(const std::string& device, const LaunchEnv& env);

}  // namespace lf::dist
