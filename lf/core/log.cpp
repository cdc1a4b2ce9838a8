#include "lf/core/log.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "lf/core/error.h"

namespace lf::log {
namespace {

std::atomic<Level> g_level{Level::kInfo};
std::mutex g_mu;
Sink g_sink;  // empty = stderr

}  // namespace

Level parse_level(const std::string& name, const std::string& source) {
  static const char* kNames[] = {"trace", "debug", "info", "warn", "error", "off"};
  for (int i = 0; i <= static_cast<int>(Level::kOff); ++i)
    if (name == kNames[i]) return static_cast<Level>(i);
  throw Error(fmt::format("{}: unknown log level '{}', expected one of trace, debug, info, warn, "
                          "error, off",
                          source, name));
}

const char* level_name(Level l) {
  static const char* kNames[] = {"trace", "debug", "info", "warn", "error", "off"};
  return kNames[static_cast<int>(l)];
}

void set_level(Level l) { g_level = l; }
Level level() { return g_level; }

void init_from_env() {
  const char* v = std::getenv("LF_LOG_LEVEL");
  if (v && *v) set_level(parse_level(v, "environment variable LF_LOG_LEVEL"));
}

void set_sink(Sink sink) {
  std::lock_guard<std::mutex> lock(g_mu);
  g_sink = std::move(sink);
}

void write(Level l, const std::string& msg) {
  if (l < level() || l == Level::kOff) return;
  std::lock_guard<std::mutex> lock(g_mu);
  if (g_sink) {
    g_sink(l, msg);
    return;
  }
  std::fprintf(stderr, "[lf %s] %s\n", level_name(l), msg.c_str());
}

}  // namespace lf::log
