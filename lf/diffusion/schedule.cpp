#include "lf/diffusion/schedule.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/core/strings.h"

namespace lf::diffusion {
namespace {

constexpr double kMaxBeta = 0.999;            // betas_for_alpha_bar's max_beta
constexpr double kCosineOffset = 0.008;       // the "s" of improved DDPM's cosine schedule
constexpr double kLinearReference = 1000.0;   // linear schedule: scale = 1000 / N
constexpr double kLinearStart = 0.0001;
constexpr double kLinearEnd = 0.02;
const char* const kDdimPrefix = "ddim";

torch::Tensor to_tensor(const std::vector<double>& v) {
  // (N) float64, owning copy
  return torch::tensor(v, torch::TensorOptions().dtype(torch::kFloat64));
}

std::vector<double> to_vector(const torch::Tensor& t) {
  auto c = t.to(torch::kCPU).to(torch::kFloat64).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

double cosine_alpha_bar(double t) {
  double c = std::cos((t + kCosineOffset) / (1.0 + kCosineOffset) * kPi / 2.0);
  return c * c;  // Python's `** 2` (pow(c, 2.0) is exact-rounded like c*c)
}

/// Python int() of a decimal section count: optional spaces and '+', digits only.
int64_t parse_count(const std::string& field, const std::string& spec) {
  std::string s = trim(field);
  if (!s.empty() && s[0] == '+') s = s.substr(1);
  bool ok = !s.empty() && s.size() <= 18 &&
            std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  LF_CHECK(ok, "timestep respacing \"{}\": \"{}\" is not a non-negative integer (expected \"ddimN\" "
           "or comma-separated step counts such as \"10,15,20\")", spec, field);
  return std::stoll(s);
}

}  // namespace

torch::Tensor cosine_betas(int64_t num_steps) {
  LF_CHECK(num_steps >= 1, "cosine beta schedule: num_steps got {}, expected >= 1", num_steps);
  std::vector<double> betas(static_cast<size_t>(num_steps));
  const double n = static_cast<double>(num_steps);
  for (int64_t i = 0; i < num_steps; ++i) {
    double t1 = static_cast<double>(i) / n;
    double t2 = static_cast<double>(i + 1) / n;
    betas[i] = std::min(1.0 - cosine_alpha_bar(t2) / cosine_alpha_bar(t1), kMaxBeta);
  }
  return to_tensor(betas);
}

torch::Tensor linear_betas(int64_t num_steps) {
  LF_CHECK(num_steps >= 1, "linear beta schedule: num_steps got {}, expected >= 1", num_steps);
  const double scale = kLinearReference / static_cast<double>(num_steps);
  const double start = scale * kLinearStart, stop = scale * kLinearEnd;
  // np.linspace(start, stop, N): i * step + start (two roundings), last element exactly stop.
  std::vector<double> betas(static_cast<size_t>(num_steps), start);
  if (num_steps > 1) {
    const double step = (stop - start) / static_cast<double>(num_steps - 1);
    for (int64_t i = 0; i < num_steps; ++i) {
      double prod = static_cast<double>(i) * step;
      betas[i] = prod + start;
    }
    betas.back() = stop;
  }
  return to_tensor(betas);
}

torch::Tensor named_betas(const std::string& name, int64_t num_steps) {
  if (name == "cosine") return cosine_betas(num_steps);
  if (name == "linear") return linear_betas(num_steps);
  LF_CHECK(false, "beta schedule: got \"{}\", expected one of cosine, linear", name);
  return {};
}

std::vector<int64_t> space_timesteps(int64_t num_steps, const std::string& spec) {
  LF_CHECK(num_steps >= 1, "timestep respacing \"{}\": num_steps got {}, expected >= 1", spec,
           num_steps);
  const std::string prefix = kDdimPrefix;
  if (spec.compare(0, prefix.size(), prefix) == 0) {
    const int64_t desired = parse_count(spec.substr(prefix.size()), spec);
    for (int64_t stride = 1; stride < num_steps; ++stride) {
      if ((num_steps + stride - 1) / stride == desired) {
        std::vector<int64_t> steps;
        for (int64_t t = 0; t < num_steps; t += stride) steps.push_back(t);
        return steps;
      }
    }
    LF_CHECK(false, "timestep respacing \"{}\": cannot create exactly {} steps out of {} with an "
             "integer stride", spec, desired, num_steps);
  }

  std::vector<int64_t> counts;
  size_t pos = 0;
  while (true) {
    size_t comma = spec.find(',', pos);
    counts.push_back(parse_count(spec.substr(pos, comma == std::string::npos ? comma : comma - pos),
                                 spec));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  const int64_t n = static_cast<int64_t>(counts.size());
  const int64_t size_per = num_steps / n, extra = num_steps % n;
  int64_t start_idx = 0;
  std::vector<int64_t> all;
  for (int64_t i = 0; i < n; ++i) {
    const int64_t size = size_per + (i < extra ? 1 : 0);
    const int64_t count = counts[i];
    LF_CHECK(size >= count, "timestep respacing \"{}\": cannot divide section {} of {} steps into {}",
             spec, i, size, count);
    const double frac_stride =
        count <= 1 ? 1.0 : static_cast<double>(size - 1) / static_cast<double>(count - 1);
    double cur = 0.0;
    for (int64_t j = 0; j < count; ++j) {
      all.push_back(start_idx + static_cast<int64_t>(std::nearbyint(cur)));  // half to even
      cur += frac_stride;
    }
    start_idx += size;
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  LF_CHECK(!all.empty(), "timestep respacing \"{}\": keeps no timesteps", spec);
  return all;
}

Schedule schedule_from_betas(const torch::Tensor& betas_t) {
  LF_CHECK(betas_t.dim() == 1 && betas_t.numel() >= 1, "diffusion betas: expected a non-empty 1-D "
           "tensor, got shape {}", detail::shape_str(betas_t.sizes().vec()));
  const std::vector<double> b = to_vector(betas_t);
  const size_t n = b.size();
  for (size_t i = 0; i < n; ++i)
    LF_CHECK(b[i] > 0.0 && b[i] <= 1.0, "diffusion betas: beta[{}] = {}, expected in (0, 1]", i, b[i]);

  std::vector<double> alpha(n), ab(n), abp(n), sab(n), s1mab(n), srab(n), srm1(n), pv(n), plv(n),
      c1(n), c2(n);
  double prod = 1.0;
  for (size_t i = 0; i < n; ++i) {
    alpha[i] = 1.0 - b[i];
    abp[i] = prod;
    prod *= alpha[i];  // np.cumprod: sequential
    ab[i] = prod;
  }
  for (size_t i = 0; i < n; ++i) {
    sab[i] = std::sqrt(ab[i]);
    s1mab[i] = std::sqrt(1.0 - ab[i]);
    srab[i] = std::sqrt(1.0 / ab[i]);
    srm1[i] = std::sqrt(1.0 / ab[i] - 1.0);
    pv[i] = b[i] * (1.0 - abp[i]) / (1.0 - ab[i]);
    c1[i] = b[i] * std::sqrt(abp[i]) / (1.0 - ab[i]);
    c2[i] = (1.0 - abp[i]) * std::sqrt(alpha[i]) / (1.0 - ab[i]);
  }
  // log(append(pv[1], pv[1:])): the first entry (pv_0 = 0) is replaced by pv_1. With one step there
  // is no pv_1 (upstream would fail); its log variance is then log(0) = -inf and never used.
  for (size_t i = 0; i < n; ++i) plv[i] = std::log(i == 0 && n > 1 ? pv[1] : pv[i]);

  Schedule s;
  s.betas = to_tensor(b);
  s.alphas_cumprod = to_tensor(ab);
  s.alphas_cumprod_prev = to_tensor(abp);
  s.sqrt_alphas_cumprod = to_tensor(sab);
  s.sqrt_one_minus_alphas_cumprod = to_tensor(s1mab);
  s.sqrt_recip_alphas_cumprod = to_tensor(srab);
  s.sqrt_recipm1_alphas_cumprod = to_tensor(srm1);
  s.posterior_variance = to_tensor(pv);
  s.posterior_log_variance_clipped = to_tensor(plv);
  s.posterior_mean_coef1 = to_tensor(c1);
  s.posterior_mean_coef2 = to_tensor(c2);
  s.timestep_map.resize(n);
  for (size_t i = 0; i < n; ++i) s.timestep_map[i] = static_cast<int64_t>(i);
  return s;
}

Schedule make_schedule(const std::string& name, int64_t num_steps) {
  return schedule_from_betas(named_betas(name, num_steps));
}

Schedule respace(const Schedule& base, const std::vector<int64_t>& use_timesteps) {
  LF_CHECK(!use_timesteps.empty(), "respace: no timesteps to keep (of {})", base.size());
  const std::vector<double> ab = to_vector(base.alphas_cumprod);
  std::vector<double> betas;
  std::vector<int64_t> map;
  double last = 1.0;
  int64_t prev = -1;
  for (int64_t t : use_timesteps) {
    LF_CHECK(t > prev && t < base.size(), "respace: timestep {} out of order or outside [0, {}) "
             "(expected sorted unique indices)", t, base.size());
    betas.push_back(1.0 - ab[t] / last);
    last = ab[t];
    map.push_back(base.timestep_map[t]);
    prev = t;
  }
  Schedule s = schedule_from_betas(to_tensor(betas));
  s.timestep_map = map;
  return s;
}

torch::Tensor extract(const torch::Tensor& table, const torch::Tensor& t, int64_t rank,
                      torch::Device device) {
  LF_CHECK(t.dim() == 1, "diffusion timesteps: expected shape (B), got {}",
           detail::shape_str(t.sizes().vec()));
  auto idx = t.to(torch::kCPU).to(torch::kLong);
  const int64_t s = table.size(0);
  if (idx.numel() > 0) {
    LF_CHECK(idx.min().item<int64_t>() >= 0 && idx.max().item<int64_t>() < s,
             "diffusion timesteps: got values in [{}, {}], expected indices in [0, {})",
             idx.min().item<int64_t>(), idx.max().item<int64_t>(), s);
  }
  std::vector<int64_t> shape(static_cast<size_t>(std::max<int64_t>(rank, 1)), 1);
  shape[0] = idx.numel();
  // (B) f64 -> (B, 1, ..., 1) f32 on device
  return table.index_select(0, idx).to(torch::kFloat32).view(shape).to(device);
}

torch::Tensor q_sample(const Schedule& s, const torch::Tensor& x0, const torch::Tensor& t,
                       const torch::Tensor& noise) {
  LF_CHECK(x0.sizes() == noise.sizes(), "q_sample: noise shape {} differs from x0 shape {}",
           detail::shape_str(noise.sizes().vec()), detail::shape_str(x0.sizes().vec()));
  LF_CHECK(x0.dim() >= 1 && t.dim() == 1 && t.size(0) == x0.size(0),
           "q_sample: timesteps shape {} does not match batch of x0 shape {}",
           detail::shape_str(t.sizes().vec()), detail::shape_str(x0.sizes().vec()));
  auto a = extract(s.sqrt_alphas_cumprod, t, x0.dim(), x0.device());
  auto b = extract(s.sqrt_one_minus_alphas_cumprod, t, x0.dim(), x0.device());
  auto first = a * x0;
  auto second = b * noise;
  return first + second;  // (B, ...)
}

}  // namespace lf::diffusion
