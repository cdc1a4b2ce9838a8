#include "lf/core/profile.h"

#include <torch/csrc/autograd/profiler_kineto.h>
#include <torch/torch.h>

#include <set>

#include "lf/core/error.h"

namespace lf {

void write_kineto_trace(const std::string& path, const std::function<void()>& f, bool cuda) {
  namespace prof = torch::autograd::profiler;
  namespace impl = torch::profiler::impl;
  const impl::ProfilerConfig config(impl::ProfilerState::KINETO);
  std::set<impl::ActivityType> acts{impl::ActivityType::CPU};
  if (cuda) acts.insert(impl::ActivityType::CUDA);
  try {
    prof::prepareProfiler(config, acts);
    prof::enableProfiler(config, acts);
  } catch (const c10::Error& e) {
    throw lf::Error(fmt::format("profile: this libtorch cannot record a Kineto trace: {}", e.what_without_backtrace()));
  }
  try {
    f();
    if (cuda) torch::cuda::synchronize();
  } catch (...) {
    prof::disableProfiler();
    throw;
  }
  try {
    prof::disableProfiler()->save(path);
  } catch (const c10::Error& e) {
    throw lf::Error(fmt::format("profile: {}: cannot write the trace: {}", path, e.what_without_backtrace()));
  }
}

}  // namespace lf
