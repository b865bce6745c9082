// tms/core/schedule.hpp: how one Simulation step visits the contacts (a compile-time policy).
//
// Both schedules give the same physics and the same summation order per particle (the particle's row of
// the half list in order, then its transposed row in order), so on one backend they agree bit for bit
// (tests/cases/test_core_schedule.hpp); they differ in where the work and the memory traffic go.
#pragma once

#include <concepts>

#include "tms/concepts.hpp"

namespace tms {

// A pass over the listed pairs evaluates each pair once and stores its result (force, torque term,
// heat, damping) per pair; a pass over particles gathers them and integrates. Fewest floating-point
// operations, the most memory traffic (64 B per touching pair written and read twice, 40 B more for
// a damped one): the host default.
// Launch: the LaunchShape of both passes (tms/concepts.hpp; CUDA reads it, host backends ignore it).
template <class Launch = LaunchShape<>>
struct BasicGatherSchedule {
  static constexpr bool fused = false;
  static constexpr const char* name = "gather";
  using launch = Launch;
};
using GatherSchedule = BasicGatherSchedule<>;

// One pass over particles: each particle evaluates every pair it belongs to, integrates and writes its
// new state to a second buffer. A pair is evaluated by both its particles, with the same inputs in the
// same order through the same code, so the two forces are exactly opposite; the pair's own particle
// (`first`) writes the new contact state. Twice the pair arithmetic, nothing stored per pair but the
// contact state: the default of bandwidth-bound backends (CUDA).
// Launch: the LaunchShape of the pass (tms/concepts.hpp). The pass is register-heavy and waits on the
// neighbours' scattered loads: on CUDA, capping its registers buys resident warps, and several lanes
// per particle (lanes_per_item: the lanes evaluate that many consecutive pairs at once, then each
// lane adds all of their actions in list order) buy parallelism. The sums keep the list order
// whatever the lanes, as GatherSchedule's do. benchmarks/RESULTS.md has the measurements behind
// tms::Cuda's choice.
template <class Launch = LaunchShape<>>
struct BasicFusedSchedule {
  static constexpr bool fused = true;
  static constexpr const char* name = "fused";
  using launch = Launch;
};
using FusedSchedule = BasicFusedSchedule<>;

template <class S>
concept PairSchedule = requires {
  { S::fused } -> std::convertible_to<bool>;
  { S::name } -> std::convertible_to<const char*>;
  typename S::launch;
};

// A backend names its preferred schedule as `using schedule = ...;`; without one, GatherSchedule.
template <class B>
struct default_schedule {
  using type = GatherSchedule;
};
template <class B>
  requires requires { typename B::schedule; }
struct default_schedule<B> {
  using type = typename B::schedule;
};
template <class B>
using default_schedule_t = typename default_schedule<B>::type;

}  // namespace tms
