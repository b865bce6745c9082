// tms/core/guard.hpp: the stability guard. Stops a run that has gone numerically unstable (a NaN or
// an infinity in a particle's state, or a particle moving more than a set fraction of its radius in one
// step) with a message naming the step, the particle and what to change.
#pragma once

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tms/concepts.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// Raised when a run goes numerically unstable; the message says what happened and what to change.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The heat equation's part of it: a step too long for its stability limit (the explicit update), or one
// that needs more sub-steps than allowed (tms::HeatSubsteps). The numbers let an application word the
// advice in its own keys.
struct HeatStepError : InstabilityError {
  HeatStepError(const std::string& message, std::size_t step_, double time_, double time_step_, double limit_)
      : InstabilityError(message), step(step_), time(time_), time_step(time_step_), limit(limit_) {}
  std::size_t step;  // the steps done before the one that failed
  double time;       // [s]
  double time_step;  // dt [s]
  double limit;      // the stability limit min_i C_i / sum_j G_ij [s]
};

// The largest |v| dt / R of the particles of view p, reduced on the backend; infinite where a particle's
// position, velocity, spin or temperature is NaN or infinite.
template <class B, class View>
double largest_step_displacement(const B& backend, const View& p, double dt) {
  return reduce_max(backend, p.size, TMS_LAMBDA(std::size_t i) -> double {
    const Vec3 x = p.position[i], v = p.velocity[i], w = p.angular_velocity[i];
    const double s = x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z + p.temperature[i];
    if (!(s - s == 0.0)) return HUGE_VAL;  // NaN or Inf somewhere
    return std::sqrt(norm2(v)) * dt / p.radius[i];
  });
}

// Names the worst particle of `host` (the particles downloaded after largest_step_displacement found
// one beyond max_step_displacement) and throws InstabilityError.
[[noreturn]] inline void report_instability(const ParticleSet& host, double dt, double max_step_displacement,
                                            std::size_t step, double time) {
  std::size_t bad = 0;
  double bad_value = -1;
  bool non_finite = false;
  for (std::size_t i = 0; i < host.size(); ++i) {
    const Vec3 x = host.position[i], v = host.velocity[i], w = host.angular_velocity[i];
    const double s = x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z + host.temperature[i];
    if (!std::isfinite(s)) {
      bad = i;
      non_finite = true;
      break;
    }
    const double d = norm(v) * dt / host.radius[i];
    if (d > bad_value) {
      bad_value = d;
      bad = i;
    }
  }
  std::ostringstream msg;
  msg << "tms::Simulation: numerically unstable at step " << step << " (t = " << time << " s): ";
  if (non_finite)
    msg << "particle " << bad << " has a NaN or infinite position, velocity or temperature. Likely cause: "
        << "a time step too large for the contact stiffness or the heat equation, or an invalid input.";
  else
    msg << "kinetic-energy blow-up: particle " << bad << " moves " << bad_value << " radii per step (limit "
        << max_step_displacement << "). Likely cause: the time step " << dt << " s is too large for the contact "
        << "stiffness (keep dt below ~1/20 of the Hertz contact period, or raise the mass scale S_m).";
  throw InstabilityError(msg.str());
}

}  // namespace tms
