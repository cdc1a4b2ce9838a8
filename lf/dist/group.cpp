// lf/dist/group.cpp — c10d process groups behind lf::dist::Group (see group.h). The c10d headers
// are only included where CMake found them usable (lf_c10d: LF_HAVE_C10D_GLOO / _NCCL).
#include "lf/dist/group.h"

#include <fmt/format.h>
#include <torch/version.h>

#include <algorithm>
#include <chrono>

#include "lf/core/error.h"
#include "lf/core/interrupt.h"

#if defined(LF_HAVE_C10D_GLOO) || defined(LF_HAVE_C10D_NCCL)
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#define LF_HAVE_C10D 1
#endif
#ifdef LF_HAVE_C10D_GLOO
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#endif
#ifdef LF_HAVE_C10D_NCCL
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

namespace lf::dist {

#ifdef LF_HAVE_C10D
#if TORCH_VERSION_MAJOR >= 2
using PgBase = c10d::Backend;       // libtorch 2.x: ProcessGroupGloo / NCCL are c10d backends
#else
using PgBase = c10d::ProcessGroup;  // libtorch 1.13: they are process groups themselves
#endif
#endif

struct Group::Impl {
#ifdef LF_HAVE_C10D
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<PgBase> pg;
#endif
  torch::Device comm_device{torch::kCPU};  // where the backend wants tensors (NCCL: the rank's GPU)
};

bool backend_available(const std::string& backend) {
#ifdef LF_HAVE_C10D_GLOO
  if (backend == "gloo") return true;
#endif
#ifdef LF_HAVE_C10D_NCCL
  if (backend == "nccl") return true;
#endif
  return false;
}

std::shared_ptr<Group> Group::single() {
  std::shared_ptr<Group> g(new Group());
  g->impl_ = std::make_unique<Impl>();
  return g;
}

Group::~Group() = default;

std::shared_ptr<Group> Group::join(const LaunchEnv& env, const torch::Device& device, bool force) {
  auto g = single();
  g->env_ = env;
  g->rank_ = env.rank;
  g->size_ = env.world_size;
  g->local_rank_ = env.local_rank;
  if (!env.distributed() && !force) return g;
  std::string backend = env.backend;
  if (backend == "auto") backend = device.is_cuda() && backend_available("nccl") ? "nccl" : "gloo";
  LF_CHECK(backend_available(backend),
           "environment: LF_DIST_BACKEND={}: this build of lf has no c10d {} process group (libtorch {}; "
           "docs/distributed.md says what a build needs)",
           env.backend, backend, TORCH_VERSION);
  LF_CHECK(backend != "nccl" || device.is_cuda(), "environment: LF_DIST_BACKEND=nccl needs a CUDA device, got {}",
           device.str());
#ifdef LF_HAVE_C10D
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(env.timeout_s * 1000));
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(env.master_port);
    so.isServer = env.rank == 0;
    so.numWorkers = static_cast<std::size_t>(env.world_size);
    so.waitWorkers = true;
    so.timeout = timeout;
    g->impl_->store = c10::make_intrusive<c10d::TCPStore>(env.master_addr, so);
#ifdef LF_HAVE_C10D_GLOO
    if (backend == "gloo") {
      auto opts = c10d::ProcessGroupGloo::Options::create();
      opts->timeout = timeout;
      opts->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(
          env.master_addr == "localhost" || env.master_addr.rfind("127.", 0) == 0 ? "127.0.0.1" : env.master_addr));
      g->impl_->pg = c10::make_intrusive<c10d::ProcessGroupGloo>(g->impl_->store, env.rank, env.world_size, opts);
    }
#endif
#ifdef LF_HAVE_C10D_NCCL
    if (backend == "nccl") {
      auto opts = c10d::ProcessGroupNCCL::Options::create();
      opts->timeout = timeout;
      g->impl_->pg = c10::make_intrusive<c10d::ProcessGroupNCCL>(g->impl_->store, env.rank, env.world_size, opts);
      g->impl_->comm_device = device;
    }
#endif
  } catch (const c10::Error& e) {
    throw Error(fmt::format("distributed: {}: joining the {} process group at {}:{} failed: {}", env.describe(),
                            backend, env.master_addr, env.master_port, e.what_without_backtrace()));
  }
  g->backend_ = backend;
#endif
  return g;
}

void Group::all_reduce_sum(std::vector<torch::Tensor>& tensors) {
#ifdef LF_HAVE_C10D
  if (!impl_->pg || tensors.empty()) return;
  // All launched, then all awaited (the backend overlaps them); in place where the tensor already
  // lives where the backend wants it, else through a copy.
  std::vector<std::vector<torch::Tensor>> lists;
  for (auto& t : tensors)
    if (t.numel() > 0) lists.push_back({t.detach().to(impl_->comm_device).contiguous()});
  if (lists.empty()) return;
  using WorkPtr = decltype(impl_->pg->allreduce(lists[0]));
  std::vector<WorkPtr> works;
  for (auto& l : lists) works.push_back(impl_->pg->allreduce(l));
  for (auto& w : works) w->wait();
  torch::NoGradGuard ng;
  size_t k = 0;
  for (auto& t : tensors) {
    if (t.numel() == 0) continue;
    if (lists[k][0].data_ptr() != t.data_ptr()) t.copy_(lists[k][0]);
    ++k;
  }
#else
  (void)tensors;
#endif
}

std::vector<double> Group::all_reduce_sum(std::vector<double> values) {
  if (size_ == 1 || values.empty()) return values;
  std::vector<torch::Tensor> t{torch::tensor(values, torch::kFloat64)};
  all_reduce_sum(t);
  auto c = t[0].contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

void Group::broadcast(std::vector<torch::Tensor>& tensors, int root) {
#ifdef LF_HAVE_C10D
  if (!impl_->pg) return;
  for (auto& t : tensors) {
    std::vector<torch::Tensor> one{t.detach().to(impl_->comm_device).contiguous()};
    c10d::BroadcastOptions o;
    o.rootRank = root;
    impl_->pg->broadcast(one, o)->wait();
    torch::NoGradGuard ng;
    if (one[0].data_ptr() != t.data_ptr()) t.copy_(one[0]);
  }
#else
  (void)tensors;
  (void)root;
#endif
}

std::vector<torch::Tensor> Group::all_gather(const torch::Tensor& local) {
#ifdef LF_HAVE_C10D
  if (!impl_->pg) return {local};
  // Rows first (they may differ), then every rank's tensor padded to the most rows.
  std::vector<torch::Tensor> rows{torch::tensor({local.dim() > 0 ? local.size(0) : int64_t{1}}, torch::kInt64)
                                      .to(impl_->comm_device)};
  std::vector<std::vector<torch::Tensor>> rows_out(1);
  for (int r = 0; r < size_; ++r) rows_out[0].push_back(torch::empty_like(rows[0]));
  impl_->pg->allgather(rows_out, rows)->wait();
  std::vector<int64_t> n;
  for (const auto& t : rows_out[0]) n.push_back(t.cpu().item<int64_t>());
  const int64_t most = *std::max_element(n.begin(), n.end());
  auto x = local.dim() == 0 ? local.reshape({1}) : local;
  int64_t row = 1;
  for (int64_t d = 1; d < x.dim(); ++d) row *= x.size(d);
  if (most == 0 || row == 0) {  // nothing to send (Gloo does not gather empty buffers)
    std::vector<torch::Tensor> none;
    for (int r = 0; r < size_; ++r) {
      auto sz = x.sizes().vec();
      sz[0] = n[static_cast<size_t>(r)];
      none.push_back(torch::zeros(sz, x.options()));
    }
    return none;
  }
  auto sizes = x.sizes().vec();
  sizes[0] = most;
  auto padded = torch::zeros(sizes, x.options().device(impl_->comm_device));
  padded.slice(0, 0, x.size(0)).copy_(x);
  std::vector<torch::Tensor> in{padded};
  std::vector<std::vector<torch::Tensor>> out(1);
  for (int r = 0; r < size_; ++r) out[0].push_back(torch::empty_like(padded));
  impl_->pg->allgather(out, in)->wait();
  std::vector<torch::Tensor> res;
  for (int r = 0; r < size_; ++r) {
    auto t = out[0][static_cast<size_t>(r)].slice(0, 0, n[static_cast<size_t>(r)]).to(local.device());
    res.push_back(local.dim() == 0 ? t.reshape({}) : t);
  }
  return res;
#else
  return {local};
#endif
}

std::vector<std::string> Group::all_gather(const std::string& local) {
  if (size_ == 1) return {local};
  auto bytes = torch::empty({static_cast<int64_t>(local.size())}, torch::kUInt8);
  std::copy(local.begin(), local.end(), bytes.data_ptr<uint8_t>());
  std::vector<std::string> res;
  for (const auto& t : all_gather(bytes)) {
    auto c = t.cpu().contiguous();
    res.emplace_back(reinterpret_cast<const char*>(c.data_ptr<uint8_t>()), static_cast<size_t>(c.numel()));
  }
  return res;
}

void Group::barrier() {
#ifdef LF_HAVE_C10D
  if (impl_->pg) impl_->pg->barrier()->wait();
#endif
}

void Group::check_all(bool ok, const std::string& error) {
  if (size_ == 1) {
    LF_CHECK(ok, "{}", error);
    return;
  }
  const auto all = all_gather(ok ? std::string() : (error.empty() ? std::string("failed") : error));
  for (size_t r = 0; r < all.size(); ++r)
    LF_CHECK(all[r].empty(), "{}", static_cast<int>(r) == rank_ ? all[r] : fmt::format("rank {}: {}", r, all[r]));
}

void run_collectively(Group& group, const std::function<void()>& body) {
  if (group.size() == 1) {
    body();
    return;
  }
  std::string error;
  bool interrupted = false;
  try {
    body();
  } catch (const Interrupted& e) {
    error = e.what();
    interrupted = true;
  } catch (const std::exception& e) {
    error = e.what();
  }
  // Each rank's outcome: "" = done, else 'I' (a stop request) or 'E' (an error) and the message.
  const auto all = group.all_gather(error.empty() ? std::string() : (interrupted ? "I" : "E") + error);
  std::string first;
  int failed = 0, stopped = 0;
  for (size_t r = 0; r < all.size(); ++r) {
    if (all[r].empty()) continue;
    ++failed;
    stopped += all[r][0] == 'I';
    if (first.empty())
      first = static_cast<int>(r) == group.rank() ? all[r].substr(1) : fmt::format("rank {}: {}", r, all[r].substr(1));
  }
  if (failed == 0) return;
  if (stopped == failed) throw Interrupted(first);
  throw Error(first);
}

std::pair<int64_t, int64_t> shard_range(int64_t n, int rank, int size) {
  LF_INTERNAL_ASSERT(size >= 1 && rank >= 0 && rank < size && n >= 0, "shard_range: rank {} of {}, n {}", rank,
                     size, n);
  const int64_t base = n / size, extra = n % size;
  const int64_t first = rank * base + std::min<int64_t>(rank, extra);
  return {first, first + base + (rank < extra ? 1 : 0)};
}

void all_reduce_gradients(Group& group, const std::vector<torch::Tensor>& params, int64_t bucket_bytes) {
  if (group.size() == 1) return;
  // Buckets of consecutive parameters with gradients, in parameter order (identical on every rank).
  std::vector<std::vector<torch::Tensor>> buckets(1);
  int64_t filled = 0;
  for (const auto& p : params) {
    const auto& g = p.grad();
    if (!g.defined()) continue;
    const int64_t bytes = g.numel() * static_cast<int64_t>(g.element_size());
    if (filled > 0 && filled + bytes > bucket_bytes) {
      buckets.emplace_back();
      filled = 0;
    }
    buckets.back().push_back(g);
    filled += bytes;
  }
  std::vector<torch::Tensor> flat;
  for (const auto& b : buckets) {
    if (b.empty()) continue;
    std::vector<torch::Tensor> views;
    for (const auto& g : b) views.push_back(g.reshape({-1}));
    flat.push_back(torch::cat(views));
  }
  group.all_reduce_sum(flat);
  torch::NoGradGuard ng;
  size_t k = 0;
  for (const auto& b : buckets) {
    if (b.empty()) continue;
    int64_t off = 0;
    for (const auto& g : b) {
      const auto n = g.numel();
      g.copy_(flat[k].slice(0, off, off + n).view_as(g));
      off += n;
    }
    ++k;
  }
}

}  // namespace lf::dist
