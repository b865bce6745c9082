// tms/core/step_hooks.hpp: what one step of a Simulation asks of the world outside it. A plain
// Simulation is the whole system and asks nothing: Simulation::step() passes LocalStep, whose calls
// are the identity or nothing and compile away. tms/distributed/ runs one Simulation per rank over its
// owned particles and ghosts and passes its own hooks to Simulation::step(hooks), so that the parts of
// a step that need the whole system see it:
//
//   heat_limit(local)             the stable heat step over the whole system [s], from this Simulation's
//                                 own (tms::HeatSubsteps: every rank takes the same sub-steps)
//   between_heat_substeps(arrays) after each heat sub-step but the last: the ghosts' temperatures
//                                 refreshed from their owners before the next sub-step reads them
//   particle_sum(b, n, f)         sum_i f(i) over the whole system's particles, with the bits of a plain
//                                 Simulation's reduce_sum(b, n, f) (the walls' reports, a punch's load)
//
// A hook may throw; the step then stops where it is (tms/distributed/ makes every rank throw).
#pragma once

#include <cstddef>

namespace tms {

struct LocalStep {
  static double heat_limit(double local) { return local; }
  template <class Arrays>
  static void between_heat_substeps(Arrays&) {}
  template <class B, class F>
  static double particle_sum(const B& backend, std::size_t n, F f) {
    return reduce_sum(backend, n, f);
  }
};

}  // namespace tms
