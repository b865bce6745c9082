// tms/core/policies.hpp: Simulation<Backend, Policies...> takes its policies in any order and leaves
// the ones not named at their defaults. Each policy is recognised by the concept it satisfies:
//
//   contact law        tms::ContactLaw           default tms::NoForce
//   heat model         tms::HeatModel            default tms::NoHeat
//   integrator         tms::Integrator           default tms::Leapfrog
//   neighbour search   tms::NeighborSearch       default tms::VerletSearch
//   step schedule      tms::StepSchedule         default the backend's (tms::default_schedule_t)
//   particle storage   tms::ParticleStorage      default tms::SoA<>
//   materials          tms::MaterialsPolicy      default tms::SingleMaterial
//   heat integration   tms::HeatIntegration      default tms::HeatInPairPass (tms::HeatSubsteps: its own clock)
//   walls              tms::WallsPolicy          default tms::NoWalls (tms/walls/walls.hpp)
//
// so tms::Simulation<tms::OpenMP, tms::TmsContact<>, Heat, tms::FusedSchedule> names the law, the heat
// model and the schedule and takes the rest. A type that is none of these, or two of one kind, is
// refused with one sentence.
#pragma once

#include <cstddef>
#include <type_traits>

#include "tms/concepts.hpp"
#include "tms/contact/no_force.hpp"
#include "tms/core/integrator.hpp"
#include "tms/core/materials.hpp"
#include "tms/core/storage.hpp"
#include "tms/neighbor/search.hpp"
#include "tms/schedule/schedule.hpp"
#include "tms/thermal/heat_integration.hpp"
#include "tms/thermal/heat_model.hpp"
#include "tms/walls/walls.hpp"

namespace tms {

namespace detail {

enum class PolicyKind { law, heat, integrator, search, schedule, storage, materials, heat_integration, walls };

template <class B, class P, PolicyKind K>
constexpr bool is_kind() {
  if constexpr (K == PolicyKind::law) return ContactLaw<P>;
  else if constexpr (K == PolicyKind::heat) return HeatModel<P>;
  else if constexpr (K == PolicyKind::integrator) return Integrator<P>;
  else if constexpr (K == PolicyKind::search) return NeighborSearch<P, B>;
  else if constexpr (K == PolicyKind::schedule) return StepSchedule<P>;
  else if constexpr (K == PolicyKind::storage) return ParticleStorage<P>;
  else if constexpr (K == PolicyKind::materials) return MaterialsPolicy<P>;
  else if constexpr (K == PolicyKind::heat_integration) return HeatIntegration<P>;
  else return WallsPolicy<P>;
}

template <class B, class P>
constexpr int kinds_of() {
  return int(is_kind<B, P, PolicyKind::law>()) + int(is_kind<B, P, PolicyKind::heat>()) +
         int(is_kind<B, P, PolicyKind::integrator>()) + int(is_kind<B, P, PolicyKind::search>()) +
         int(is_kind<B, P, PolicyKind::schedule>()) + int(is_kind<B, P, PolicyKind::storage>()) +
         int(is_kind<B, P, PolicyKind::materials>()) + int(is_kind<B, P, PolicyKind::heat_integration>()) +
         int(is_kind<B, P, PolicyKind::walls>());
}

// The first of Ps of kind K, or Default.
template <class B, PolicyKind K, class Default, class... Ps>
struct pick {
  using type = Default;
};
template <class B, PolicyKind K, class Default, class P, class... Ps>
struct pick<B, K, Default, P, Ps...> {
  using type = std::conditional_t<is_kind<B, P, K>(), P, typename pick<B, K, Default, Ps...>::type>;
};

template <class B, PolicyKind K, class... Ps>
constexpr int count_kind() {
  return (int(is_kind<B, Ps, K>()) + ... + 0);
}

}  // namespace detail

// The policies of one Simulation, sorted out.
template <class B, class... Ps>
struct SimulationPolicies {
  static_assert(((detail::kinds_of<B, Ps>() >= 1) && ...),
                "tms::Simulation: a policy is none of a contact law, a heat model, an integrator, a neighbour "
                "search, a step schedule, a particle storage, a materials policy, a heat integration or a walls "
                "policy (check its members against the concepts of tms/concepts.hpp and beside each policy)");
  static_assert(((detail::kinds_of<B, Ps>() <= 1) && ...),
                "tms::Simulation: a policy satisfies the concepts of two kinds of policy, so its role is ambiguous");
  static_assert(detail::count_kind<B, detail::PolicyKind::law, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::heat, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::integrator, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::search, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::schedule, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::storage, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::materials, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::heat_integration, Ps...>() <= 1 &&
                    detail::count_kind<B, detail::PolicyKind::walls, Ps...>() <= 1,
                "tms::Simulation: two policies of the same kind (two contact laws, two heat models, ...); compose "
                "them into one (tms::TmsContact<...>, tms::Heat<...>, tms::Walls<...>)");

  using law = typename detail::pick<B, detail::PolicyKind::law, NoForce, Ps...>::type;
  using heat = typename detail::pick<B, detail::PolicyKind::heat, NoHeat, Ps...>::type;
  using integrator = typename detail::pick<B, detail::PolicyKind::integrator, Leapfrog, Ps...>::type;
  using search = typename detail::pick<B, detail::PolicyKind::search, VerletSearch, Ps...>::type;
  using schedule = typename detail::pick<B, detail::PolicyKind::schedule, default_schedule_t<B>, Ps...>::type;
  using storage = typename detail::pick<B, detail::PolicyKind::storage, SoA<>, Ps...>::type;
  using materials = typename detail::pick<B, detail::PolicyKind::materials, SingleMaterial, Ps...>::type;
  using heat_integration = typename detail::pick<B, detail::PolicyKind::heat_integration, HeatInPairPass, Ps...>::type;
  using walls = typename detail::pick<B, detail::PolicyKind::walls, NoWalls, Ps...>::type;
};

}  // namespace tms
