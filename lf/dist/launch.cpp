// lf/dist/launch.cpp — the torchrun / Slurm environment of a process (see launch.h).
#include "lf/dist/launch.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>

#include "lf/core/error.h"
#include "lf/core/strings.h"

namespace lf::dist {
namespace {

constexpr int kMaxPort = 65535;
constexpr int kMaxWorld = 1 << 20;

/// A whole decimal integer in [lo, hi], or an lf::Error naming the variable.
int parse_int(const std::string& name, const std::string& value, int lo, int hi, const char* what) {
  const std::string v = trim(value);
  char* end = nullptr;
  errno = 0;
  const long long x = v.empty() ? 0 : std::strtoll(v.c_str(), &end, 10);
  LF_CHECK(!v.empty() && end && *end == '\0' && errno == 0 && x >= lo && x <= hi,
           "environment: {}={}: expected {} (a whole number in [{}, {}])", name, value, what, lo, hi);
  return static_cast<int>(x);
}

double parse_seconds(const std::string& name, const std::string& value) {
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  LF_CHECK(!value.empty() && end && *end == '\0' && x > 0 && x <= 86400,
           "environment: {}={}: expected a timeout in seconds in (0, 86400]", name, value);
  return x;
}

}  // namespace

std::string LaunchEnv::describe() const {
  if (!distributed()) return "a single process";
  return fmt::format("rank {} of {} ({}, {}:{}, {})", rank, world_size, source, master_addr, master_port, backend);
}

std::string first_slurm_host(const std::string& nodelist) {
  const std::string s = trim(nodelist);
  // The first entry: up to the first ',' that is not inside brackets.
  size_t depth = 0, end = s.size();
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '[') ++depth;
    if (s[i] == ']' && depth > 0) --depth;
    if (s[i] == ',' && depth == 0) {
      end = i;
      break;
    }
  }
  std::string first = s.substr(0, end);
  const size_t open = first.find('[');
  if (open == std::string::npos) return first;
  const size_t close = first.find(']', open);
  LF_CHECK(close != std::string::npos, "environment: SLURM_JOB_NODELIST={}: unbalanced '['", nodelist);
  // "node[03-05,9]" -> the first range's first number, zero padding kept.
  std::string inner = first.substr(open + 1, close - open - 1);
  inner = inner.substr(0, inner.find_first_of(",-"));
  LF_CHECK(!inner.empty(), "environment: SLURM_JOB_NODELIST={}: expected host names like node[01-04]", nodelist);
  return first.substr(0, open) + inner + first.substr(close + 1);
}

LaunchEnv read_launch_env(const EnvLookup& env) {
  LaunchEnv e;
  const auto rank = env("RANK"), world = env("WORLD_SIZE");
  const auto srank = env("SLURM_PROCID"), sworld = env("SLURM_NTASKS");
  if (rank || world) {
    LF_CHECK(rank && world, "environment: {} is set but {} is not; expected both (as torchrun sets them)",
             rank ? "RANK" : "WORLD_SIZE", rank ? "WORLD_SIZE" : "RANK");
    e.source = "torchrun";
    e.world_size = parse_int("WORLD_SIZE", *world, 1, kMaxWorld, "the number of processes");
    e.rank = parse_int("RANK", *rank, 0, kMaxWorld, "this process's rank");
    const auto local = env("LOCAL_RANK");
    e.local_rank = local ? parse_int("LOCAL_RANK", *local, 0, kMaxWorld, "the rank on this machine") : e.rank;
  } else if (srank && sworld) {
    e.source = "slurm";
    e.world_size = parse_int("SLURM_NTASKS", *sworld, 1, kMaxWorld, "the number of tasks");
    e.rank = parse_int("SLURM_PROCID", *srank, 0, kMaxWorld, "this task's rank");
    const auto local = env("SLURM_LOCALID");
    e.local_rank = local ? parse_int("SLURM_LOCALID", *local, 0, kMaxWorld, "the task's rank on its node") : 0;
  }
  LF_CHECK(e.rank < e.world_size, "environment: {}={}: expected a rank below {}={}",
           e.source == "slurm" ? "SLURM_PROCID" : "RANK", e.rank, e.source == "slurm" ? "SLURM_NTASKS" : "WORLD_SIZE",
           e.world_size);
  if (const auto addr = env("MASTER_ADDR")) {
    LF_CHECK(!trim(*addr).empty(), "environment: MASTER_ADDR is empty; expected the rank-0 host name or address");
    e.master_addr = trim(*addr);
  } else if (e.source == "slurm") {
    if (const auto ip = env("SLURM_LAUNCH_NODE_IPADDR")) e.master_addr = trim(*ip);
    else if (const auto nodes = env("SLURM_JOB_NODELIST")) e.master_addr = first_slurm_host(*nodes);
  } else if (e.distributed()) {
    throw Error("environment: WORLD_SIZE > 1 but MASTER_ADDR is unset; expected the rank-0 host (torchrun sets it)");
  }
  if (const auto port = env("MASTER_PORT")) e.master_port = parse_int("MASTER_PORT", *port, 1, kMaxPort, "a TCP port");
  if (const auto b = env("LF_DIST_BACKEND")) {
    e.backend = trim(*b);
    LF_CHECK(e.backend == "auto" || e.backend == "gloo" || e.backend == "nccl",
             "environment: LF_DIST_BACKEND={}: expected auto, gloo or nccl", *b);
  }
  if (const auto t = env("LF_DIST_TIMEOUT_S")) e.timeout_s = parse_seconds("LF_DIST_TIMEOUT_S", *t);
  return e;
}

LaunchEnv read_launch_env() {
  return read_launch_env([](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (!v) return std::nullopt;
    return std::string(v);
  });
}

std::string place_device(const std::string& device, const LaunchEnv& env) {
  if (device == "cuda" && env.distributed()) return fmt::format("cuda:{}", env.local_rank);
  return device;
}

}  // namespace lf::dist
