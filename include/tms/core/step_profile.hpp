// tms/core/step_profile.hpp: where a Simulation's sampled steps spend their time (Simulation::profile(),
// every config.profile_interval steps), each part timed between backend fences.
#pragma once

#include <chrono>
#include <cstddef>

namespace tms {

// The sampled steps' parts: the neighbour check and rebuild, the step's pass, the heat sub-steps
// (tms::HeatSubsteps).
struct StepProfile {
  std::size_t samples = 0;
  double list = 0, pass = 0, heat = 0;  // [s], summed over the samples
  double heat_share() const { return list + pass + heat > 0 ? heat / (list + pass + heat) : 0.0; }
  StepProfile& operator+=(const StepProfile& o) {
    samples += o.samples, list += o.list, pass += o.pass, heat += o.heat;
    return *this;
  }
};

namespace detail {
// Wall time between backend fences, on sampled steps only.
template <class B>
struct StopWatch {
  const B& backend;
  bool on;
  std::chrono::steady_clock::time_point last;
  StopWatch(const B& b, bool sampled) : backend(b), on(sampled) {
    if (on) fence(backend), last = std::chrono::steady_clock::now();
  }
  void lap(double& into) {
    if (!on) return;
    fence(backend);
    const auto now = std::chrono::steady_clock::now();
    into += std::chrono::duration<double>(now - last).count();
    last = now;
  }
};
}  // namespace detail

}  // namespace tms
