#include "lf/core/cuda_graph.h"

#include <map>
#include <mutex>
#include <utility>

#if defined(LF_HAVE_CUDA_GRAPH) && LF_HAVE_CUDA_GRAPH
#include <ATen/cuda/CUDAGraph.h>
#include <c10/cuda/CUDAGuard.h>
#include <c10/cuda/CUDAStream.h>
#endif
#if defined(LF_HAVE_CUDA_MEMSTATS) && LF_HAVE_CUDA_MEMSTATS
#include <c10/cuda/CUDACachingAllocator.h>
#endif

namespace lf {

bool cuda_graphs_built() {
#if defined(LF_HAVE_CUDA_GRAPH) && LF_HAVE_CUDA_GRAPH
  return true;
#else
  return false;
#endif
}

#if defined(LF_HAVE_CUDA_GRAPH) && LF_HAVE_CUDA_GRAPH
namespace {

std::string signature(const TensorList& in) {
  std::string s;
  for (const auto& t : in) {
    s += fmt::format("{}:{}", c10::toString(t.scalar_type()), t.device().str());
    for (auto d : t.sizes()) s += fmt::format(":{}", d);
    s += ";";
  }
  return s;
}

struct Captured {
  TensorList in, out;  // static buffers the graph reads and writes
  std::unique_ptr<at::cuda::CUDAGraph> graph;
};

struct GraphState {
  TensorListFn f;
  std::shared_ptr<GraphStatus> status;
  std::map<std::string, Captured> graphs;
  bool eager = false;  // a capture failed: run f from now on

  Captured* capture(const std::string& key, const TensorList& in) {
    Captured c;
    for (const auto& t : in) c.in.push_back(t.clone());
    torch::cuda::synchronize();
    auto stream = c10::cuda::getStreamFromPool(/*isHighPriority=*/false, in.front().device().index());
    try {
      c10::cuda::CUDAStreamGuard guard(stream);
      (void)f(c.in);  // warm-up outside the capture
      stream.synchronize();
      c.graph = std::make_unique<at::cuda::CUDAGraph>();
      c.graph->capture_begin();
      try {
        c.out = f(c.in);
      } catch (...) {
        try {
          c.graph->capture_end();
        } catch (...) {
        }
        throw;
      }
      c.graph->capture_end();
    } catch (const std::exception& e) {
      eager = true;
      status->failure = e.what();
      torch::cuda::synchronize();
      return nullptr;
    }
    torch::cuda::synchronize();
    ++status->captures;
    return &graphs.emplace(key, std::move(c)).first->second;
  }
};

}  // namespace

TensorListFn graphed(TensorListFn f, std::shared_ptr<GraphStatus> status) {
  auto state = std::make_shared<GraphState>();
  state->f = std::move(f);
  state->status = status ? std::move(status) : std::make_shared<GraphStatus>();
  return [state](const TensorList& in) -> TensorList {
    bool cuda = !in.empty();
    for (const auto& t : in) cuda = cuda && t.defined() && t.is_cuda();
    if (!cuda || state->eager) return state->f(in);
    const auto key = signature(in);
    auto it = state->graphs.find(key);
    Captured* c = it != state->graphs.end() ? &it->second : state->capture(key, in);
    if (!c) return state->f(in);
    for (size_t i = 0; i < in.size(); ++i) c->in[i].copy_(in[i]);
    c->graph->replay();
    ++state->status->replays;
    TensorList out;
    for (const auto& t : c->out) out.push_back(t.clone());  // the next replay overwrites the buffers
    return out;
  };
}
#else
TensorListFn graphed(TensorListFn f, std::shared_ptr<GraphStatus>) { return f; }
#endif

TensorListFn shared_graphed(const std::string& key, const std::function<TensorListFn()>& make,
                            std::shared_ptr<GraphStatus>& status) {
  static std::mutex mu;
  // Never destroyed: the graphs hold CUDA memory that must not be freed after CUDA's teardown.
  static auto* cache = new std::map<std::string, std::pair<TensorListFn, std::shared_ptr<GraphStatus>>>();
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache->find(key);
  if (it == cache->end()) {
    auto st = std::make_shared<GraphStatus>();
    it = cache->emplace(key, std::make_pair(graphed(make(), st), st)).first;
  }
  status = it->second.second;
  return it->second.first;
}

int64_t cuda_peak_bytes(int device_index) {
#if defined(LF_HAVE_CUDA_MEMSTATS) && LF_HAVE_CUDA_MEMSTATS
  const auto st = c10::cuda::CUDACachingAllocator::getDeviceStats(static_cast<c10::DeviceIndex>(device_index));
  return static_cast<int64_t>(st.allocated_bytes[0].peak);  // [0] = StatType::AGGREGATE
#else
  (void)device_index;
  return -1;
#endif
}

void reset_cuda_peak(int device_index) {
#if defined(LF_HAVE_CUDA_MEMSTATS) && LF_HAVE_CUDA_MEMSTATS
  c10::cuda::CUDACachingAllocator::resetPeakStats(static_cast<c10::DeviceIndex>(device_index));
#else
  (void)device_index;
#endif
}

}  // namespace lf
