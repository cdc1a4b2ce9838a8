// lf/core/cuda_graph.h — CUDA graphs for fixed-shape tensor functions, and the CUDA allocator's
// peak statistic. graphed(f) returns a function equal to f that, for CUDA inputs, runs f once on a
// side stream (warm-up: cuBLAS handles, cached kernels), captures it once per input signature
// (shapes, dtypes, device) into a graph over static input buffers, and afterwards copies the
// inputs into those buffers and replays the graph: one launch instead of hundreds of kernel
// launches. f must read nothing from the device on the host and draw no random numbers (the
// InterGen denoiser in eval mode and the adapter's optimiser loop do neither); anything f reads
// besides its inputs (weights, constants) is baked into the graph by address. When a capture fails
// the function runs eagerly from then on and the status says why. Built only where libtorch has
// CUDA graphs (cuda_graphs_built()); elsewhere graphed(f) is f.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lf {

using TensorList = std::vector<torch::Tensor>;
using TensorListFn = std::function<TensorList(const TensorList&)>;

/// What a graphed function did: captures (one per input signature), replays, and the error of a
/// failed capture (then it runs eagerly).
struct GraphStatus {
  int64_t captures = 0;
  int64_t replays = 0;
  std::string failure;
};

/// Whether this build can capture CUDA graphs (libtorch with CUDA and ATen/cuda/CUDAGraph.h).
bool cuda_graphs_built();

/// f, replayed from captured graphs on CUDA inputs (see the header comment). The results are fresh
/// tensors (clones of the graph's outputs). `status` (optional) is updated as it runs.
TensorListFn graphed(TensorListFn f, std::shared_ptr<GraphStatus> status = nullptr);

/// graphed(make()) shared by the whole process under `key` (made on the first call with it): hooks
/// built per sample reuse one capture. `status` is set to that function's status. The functions
/// are never destroyed: their graphs hold CUDA memory, which must not be freed after CUDA's teardown.
TensorListFn shared_graphed(const std::string& key, const std::function<TensorListFn()>& make,
                            std::shared_ptr<GraphStatus>& status);

/// Peak CUDA memory allocated on the device since the last reset, in bytes (-1 where the build
/// has no CUDA allocator statistics).
int64_t cuda_peak_bytes(int device_index);
void reset_cuda_peak(int device_index);

}  // namespace lf
