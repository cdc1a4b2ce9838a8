// lf/dist/group.h — lf's handle on a torch.distributed c10d process group: the ranks join through
// c10d's TCPStore at MASTER_ADDR:MASTER_PORT (rank 0 serves it) and talk through ProcessGroupGloo
// (CPU tensors; CUDA tensors go through the host) or ProcessGroupNCCL (CUDA tensors). A world of
// one is a Group with no process group, whose collectives return their input, so the single-process
// code path is the distributed one with size() == 1. Also here: the contiguous shard of n items a
// rank owns, and the bucketed gradient all-reduce of data-parallel training (docs/distributed.md).
//
// Every rank must call the same collectives in the same order; check_all() turns one rank's
// failure into the same lf::Error on every rank instead of a hang at the next collective.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lf/dist/launch.h"

namespace lf::dist {

inline constexpr int64_t kDefaultBucketBytes = 25 << 20;  ///< PyTorch DDP's bucket_cap_mb = 25

/// Whether this build can form a process group of more than one rank with the backend.
bool backend_available(const std::string& backend);

class Group {
 public:
  /// A world of one: no store, no process group.
  static std::shared_ptr<Group> single();
  /// Joins the job `env` describes (a single process when env.world_size == 1 unless `force`,
  /// which makes a real process group of one, e.g. to test the NCCL path on one GPU). `device`
  /// picks the backend under "auto": NCCL for CUDA when built with it, else Gloo. lf::Error when the
  /// backend is not in this build or the rendezvous fails within env.timeout_s.
  static std::shared_ptr<Group> join(const LaunchEnv& env, const torch::Device& device, bool force = false);
  ~Group();

  int rank() const { return rank_; }
  int size() const { return size_; }
  int local_rank() const { return local_rank_; }
  bool is_main() const { return rank_ == 0; }
  const std::string& backend() const { return backend_; }  ///< "none", "gloo" or "nccl"
  const LaunchEnv& env() const { return env_; }

  /// Element-wise sums over the ranks, in place (tensors keep their device and dtype).
  void all_reduce_sum(std::vector<torch::Tensor>& tensors);
  std::vector<double> all_reduce_sum(std::vector<double> values);
  /// Rank `root`'s tensors on every rank, in place.
  void broadcast(std::vector<torch::Tensor>& tensors, int root = 0);
  /// Every rank's tensor, by rank. Sizes may differ in dim 0 only; dtype must match.
  std::vector<torch::Tensor> all_gather(const torch::Tensor& local);
  std::vector<std::string> all_gather(const std::string& local);
  void barrier();
  /// Call on every rank with whether its part succeeded (and why not): returns when all did,
  /// throws lf::Error("rank k: <its message>") on every rank when any did not (lowest rank first).
  void check_all(bool ok, const std::string& error = "");

 private:
  Group() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int rank_ = 0, size_ = 1, local_rank_ = 0;
  std::string backend_ = "none";
  LaunchEnv env_;
};

/// Runs `body` on this rank so that a failure anywhere fails every rank alike: with one rank it
/// simply calls it; with several, an exception on any rank becomes, after all ranks finished
/// `body`, the same lf::Error on every rank (lf::Interrupted when every failure was a stop request).
void run_collectively(Group& group, const std::function<void()>& body);

/// Items [first, last) of n that `rank` of `size` owns: contiguous, sizes differing by at most 1.
std::pair<int64_t, int64_t> shard_range(int64_t n, int rank, int size);

/// Sums the gradients of `params` over the ranks, in buckets of about `bucket_bytes` (each bucket
/// one flat all-reduce, like DDP's). Parameters without a gradient are skipped on every rank alike.
void all_reduce_gradients(Group& group, const std::vector<torch::Tensor>& params,
                          int64_t bucket_bytes = kDefaultBucketBytes);

}  // namespace lf::dist
