// lf/core/profile.h — a Kineto trace (CPU ops and CUDA kernels, graph replays included where CUPTI
// records them) of one function, saved as a Chrome trace for chrome://tracing, Perfetto or
// scripts/trace_summary.py. Needs a libtorch built with Kineto (the PyTorch wheels); Debian's
// libtorch has none and the call throws lf::Error saying so.
#pragma once

#include <functional>
#include <string>

namespace lf {

/// Runs f once under the profiler (synchronising CUDA before the trace is taken when `cuda`) and
/// writes the trace to `path`.
void write_kineto_trace(const std::string& path, const std::function<void()>& f, bool cuda);

}  // namespace lf
