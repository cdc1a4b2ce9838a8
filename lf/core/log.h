// lf/core/log.h — the one logging facade of lf (fmt based).
//
// Levels: trace < debug < info < warn < error < off. The level comes from set_level(), the app's
// --log-level flag, or the LF_LOG_LEVEL environment variable (validated: a bad value is an
// lf::Error listing the allowed names). Library code logs sparingly (debug/trace) and never prints
// results: results go into result structs; apps decide what to print.
#pragma once

#include <fmt/format.h>

#include <functional>
#include <string>

namespace lf::log {

enum class Level { kTrace = 0, kDebug, kInfo, kWarn, kError, kOff };

/// Parses "trace|debug|info|warn|error|off"; throws lf::Error naming `source` otherwise.
Level parse_level(const std::string& name, const std::string& source);
const char* level_name(Level l);

void set_level(Level l);
Level level();
/// Reads LF_LOG_LEVEL if set (throws on a bad value); otherwise leaves the level unchanged.
void init_from_env();

/// Where formatted lines go (default: stderr with a "[lf info] " prefix). Tests capture with this.
using Sink = std::function<void(Level, const std::string&)>;
void set_sink(Sink sink);

void write(Level l, const std::string& msg);

template <typename... Args>
void logf(Level l, fmt::format_string<Args...> f, Args&&... args) {
  if (l < level()) return;
  write(l, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace lf::log

#define LF_LOG_TRACE(...) ::lf::log::logf(::lf::log::Level::kTrace, __VA_ARGS__)
#define LF_LOG_DEBUG(...) ::lf::log::logf(::lf::log::Level::kDebug, __VA_ARGS__)
#define LF_LOG_INFO(...) ::lf::log::logf(::lf::log::Level::kInfo, __VA_ARGS__)
#define LF_LOG_WARN(...) ::lf::log::logf(::lf::log::Level::kWarn, __VA_ARGS__)
#define LF_LOG_ERROR(...) ::lf::log::logf(::lf::log::Level::kError, __VA_ARGS__)
