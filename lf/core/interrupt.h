// lf/core/interrupt.h — stopping long runs cleanly. Apps install handlers for SIGINT/SIGTERM that
// only set a flag (the second signal gets the default action: an immediate exit, still safe because
// every output is written to a temporary name and renamed). Library loops (lf train's steps,
// lf ablate's cells, lf eval's generated items) check the flag at points where everything finished
// so far is on disk, then stop: train saves a resumable ckpt_<step> and returns, ablate/eval throw
// lf::Interrupted. Re-running the same command resumes from what was kept.
#pragma once

#include <string>

#include "lf/core/error.h"

namespace lf {

/// Thrown by a library loop that stopped because a stop was requested (exit code kExitInterrupted).
class Interrupted : public Error {
 public:
  explicit Interrupted(const std::string& what) : Error(what) {}
};

constexpr int kExitInterrupted = 130;  ///< 128 + SIGINT, what shells report for Ctrl-C

/// SIGINT and SIGTERM set the stop flag; a second one restores the default action first.
void install_stop_handlers();
/// Whether a stop was requested (a handled signal, or request_stop()).
bool stop_requested();
/// Sets / clears the flag (tests, or an app's own reason to stop).
void request_stop();
void clear_stop();

}  // namespace lf
