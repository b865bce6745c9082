// tms/thermal/heat_integration.hpp: how a Simulation integrates the heat equation (eq. 11), a policy of
// its own beside the heat model (which says what the mechanisms are):
//
//   tms::HeatInPairPass            the explicit update inside the step's pass (the default): one explicit
//                                  step of dt, stable for dt < min_i C_i / sum_j G_ij (docs/heat.md);
//   tms::HeatSubsteps<MaxSubsteps, SafetyPercent>  heat on its own clock: the step's pass stores each
//                                  contact's conductance G_ij, then the temperatures take n explicit
//                                  sub-steps of dt/n over those conductances, n = ceil(dt / (safety x the limit)),
//                                  recomputed every step; at most MaxSubsteps (a run that needs more is
//                                  stopped with what to change). With n = 1 it gives the same bits as
//                                  HeatInPairPass.
//
// Both conserve heat exactly in conduction (each contact's exchange enters its two particles with
// opposite signs); the mechanical step, its time step and its cost are the same.
#pragma once

#include <concepts>
#include <cstddef>

namespace tms {

struct HeatInPairPass {
  static constexpr bool in_pair_pass = true;
  static constexpr const char* name = "explicit, in the pair pass";
};

// SafetyPercent: each sub-step is at most this percentage of the stability limit (100 would sit on it;
// less buys accuracy with more sub-steps: below the limit every new temperature lies within its own and
// its neighbours' old ones, but two particles' difference may still change sign in one sub-step).
template <std::size_t MaxSubsteps = 64, unsigned SafetyPercent = 90>
struct HeatSubsteps {
  static_assert(MaxSubsteps >= 1, "tms::HeatSubsteps: at least one sub-step");
  static_assert(SafetyPercent >= 1 && SafetyPercent <= 100, "tms::HeatSubsteps: SafetyPercent in [1, 100]");
  static constexpr bool in_pair_pass = false;
  static constexpr std::size_t max_substeps = MaxSubsteps;
  static constexpr double safety = SafetyPercent / 100.0;
  static constexpr const char* name = "explicit sub-steps";
};

template <class H>
concept HeatIntegration = requires {
  { H::in_pair_pass } -> std::convertible_to<bool>;
  { H::name } -> std::convertible_to<const char*>;
} && (H::in_pair_pass || requires {
  { H::max_substeps } -> std::convertible_to<std::size_t>;
  { H::safety } -> std::convertible_to<double>;
});

}  // namespace tms
