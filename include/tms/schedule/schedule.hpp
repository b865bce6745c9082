// tms/schedule/schedule.hpp: what a step schedule is. A schedule decides how one step visits the
// contacts and the particles, and what it keeps between the two (a compile-time policy of Simulation);
// the physics it runs is tms::StepPhysics (tms/core/step_physics.hpp), the same for every schedule, and
// every schedule sums each particle's pairs in the same order (its row of the half list, then its
// transposed row), so on one backend all schedules agree bit for bit
// (tests/cases/test_core_schedule.hpp). The two of the library, each in a file of its own:
//
//   tms::GatherSchedule (tms/schedule/gather.hpp)  a pass over the pairs that stores each pair's result,
//                                                  then a pass over the particles that gathers them
//   tms::FusedSchedule  (tms/schedule/fused.hpp)   one pass over the particles that evaluates each pair
//                                                  from both sides and stores nothing per pair
//
// A schedule is a tag with `name`, `launch` (a LaunchShape, tms/core/execution.hpp) and a member
// template `engine<Physics, B, Storage>`: a class that owns the schedule's buffers and runs
//   void resize(std::size_t particles, std::size_t pairs);       // after every neighbour-list build
//   void step(const B&, ParticleArrays<B, Storage>&, ContactStore<B, Physics>&, const PairListView&,
//             const typename Physics::Constants&);               // one step: pairs and particles
//   std::size_t memory_bytes() const;
// A third schedule is one such file.
#pragma once

#include <concepts>

#include "tms/core/execution.hpp"

namespace tms {

template <class S>
concept StepSchedule = requires {
  { S::name } -> std::convertible_to<const char*>;
  typename S::launch;
  typename S::template engine<void, void, void>;
};

template <class Launch>
struct BasicGatherSchedule;
template <class Launch>
struct BasicFusedSchedule;

// A backend names its preferred schedule as `using schedule = ...;`; without one, GatherSchedule.
template <class B>
struct default_schedule {
  using type = BasicGatherSchedule<LaunchShape<>>;
};
template <class B>
  requires requires { typename B::schedule; }
struct default_schedule<B> {
  using type = typename B::schedule;
};
template <class B>
using default_schedule_t = typename default_schedule<B>::type;

}  // namespace tms
