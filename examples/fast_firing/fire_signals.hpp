// fire_signals.hpp: SIGINT (Ctrl-C), SIGTERM (kill, timeout, batch schedulers, container stops) and
// SIGHUP (a closed terminal) all ask the run to stop cleanly: the current step finishes, the outputs
// and a checkpoint are written, the run prints how to continue and exits with 128 + the signal's
// number (130, 143, 129). A second signal of the same kind ends the process at once, as the default
// action would (every file is replaced atomically, so each stays whole; the last checkpoint stays).
#pragma once

#include <atomic>
#include <csignal>

namespace fire {

inline std::atomic<int> stop_signal{0};

extern "C" inline void on_stop_signal(int sig) {
  if (stop_signal.load() == sig) {  // asked twice: stop now (signal() and raise() are async-signal-safe)
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  stop_signal.store(sig);
}

// While it lives, the three signals set stop_signal; its destructor restores the earlier handlers.
class StopSignals {
 public:
  StopSignals() {
    stop_signal.store(0);
    for (int k = 0; k < count; ++k) {
      struct sigaction a{};
      a.sa_handler = on_stop_signal;
      sigemptyset(&a.sa_mask);
      a.sa_flags = SA_RESTART;  // a write interrupted by the signal goes on
      sigaction(signals[k], &a, &previous_[k]);
    }
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals() {
    for (int k = 0; k < count; ++k) sigaction(signals[k], &previous_[k], nullptr);
  }

  // The signal that asked to stop, 0 if none.
  static int requested() { return stop_signal.load(); }

  static const char* name(int sig) { return sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "SIGINT"; }

 private:
  static constexpr int count = 3;
  static constexpr int signals[count] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction previous_[count]{};
};

}  // namespace fire
