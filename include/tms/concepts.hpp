// tms/concepts.hpp: what a backend, a contact law and a heat mechanism must provide. Simulation<...>
// checks its policies against these (and against the concepts beside the other policies: HeatModel in
// tms/thermal/heat_model.hpp, Integrator in tms/core/integrator.hpp, NeighborSearch in
// tms/neighbor/search.hpp, StepSchedule in tms/schedule/schedule.hpp, ParticleStorage in
// tms/core/storage.hpp, MaterialsPolicy in tms/core/materials.hpp) and rejects a bad policy with one
// sentence. Each concept is testable alone: static_assert(!ContactLaw<Broken>).
#pragma once

#include <concepts>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"
#include "tms/core/execution.hpp"

namespace tms {

// ---- backends ------------------------------------------------------------------------------
// A backend is a tag type with an instance (ArborX/Thrust style) that every algorithm takes first. It
// names its storage (`template <class T> using vector`, with resize, size, swap and capacity) and
// provides, as free functions in namespace tms found by argument-dependent lookup:
//   parallel_for(b, n, f)                 f(i) for i in [0, n), any order, no two i at once on one datum
//   reduce_sum(b, n, f) -> double         the sum of f(i), the same bits on every call for one n
//                                         (a NaN or an infinity in any f(i) gives what IEEE addition gives)
//   reduce_max(b, n, f), reduce_min(...)  the largest / smallest f(i), exact; NaN if any f(i) is NaN;
//                                         -inf / +inf for n = 0
//   exclusive_scan(b, in, out) -> T       out[i] = sum of in[k < i] (out may be in); returns the total
//   stable_sort_by_key(b, keys, values)   sorts both by key, equal keys in their old order
//   to_host(b, v) -> std::vector<T>, from_host(b, host, v)
//   raw(v) -> T*                          through a raw_access<vector> specialisation (tms/core/execution.hpp)
//   fence(b)                              every kernel launched so far has finished
// and may overload the loops of tms/core/execution.hpp (launch shapes, lanes, balanced and staged
// loops), which otherwise fall back on parallel_for. tests/cases/test_core_backend.hpp checks each
// backend against this contract, the NaN cases included.
namespace detail {
struct ProbeIndexFunction {
  TMS_HD void operator()(std::size_t) const {}
};
struct ProbeValueFunction {
  TMS_HD double operator()(std::size_t) const { return 0.0; }
};
}  // namespace detail

template <class B>
concept Backend = std::copy_constructible<B> &&
    requires {
      typename B::template vector<double>;
      typename B::template vector<int>;
      { B::name } -> std::convertible_to<const char*>;
    } &&
    requires(const B& b, std::size_t n, typename B::template vector<int>& ints,
             typename B::template vector<long long>& keys, const std::vector<int>& host) {
      parallel_for(b, n, detail::ProbeIndexFunction{});
      { reduce_sum(b, n, detail::ProbeValueFunction{}) } -> std::same_as<double>;
      { reduce_max(b, n, detail::ProbeValueFunction{}) } -> std::same_as<double>;
      { reduce_min(b, n, detail::ProbeValueFunction{}) } -> std::same_as<double>;
      { exclusive_scan(b, ints, ints) } -> std::same_as<int>;
      stable_sort_by_key(b, keys, ints);
      { to_host(b, ints) } -> std::same_as<std::vector<int>>;
      from_host(b, host, ints);
      { raw(ints) } -> std::same_as<int*>;
      fence(b);
      ints.resize(n);
      ints.swap(ints);
      { ints.size() } -> std::convertible_to<std::size_t>;
      { ints.capacity() } -> std::convertible_to<std::size_t>;
    };

// ---- contact laws --------------------------------------------------------------------------
// A contact law is a struct with a nested aggregate Params (SI constants, precomputed on the host), a
// nested trivially copyable State (per-contact history that survives neighbour-list rebuilds), and
//   static ContactForce eval(const Params&, const ContactGeometry&, State&);   // per step
//   static State initial_state(const Params&, const ContactGeometry&, bool at_start);
// where at_start is true for contacts present when the simulation starts (the green body). eval may
// return a type derived from ContactForce (ContactForceCouple: a torque of its own besides the
// tangential force's). Optional members:
//   static constexpr bool implicit_damping = true;        the integrator solves the returned damping
//   static double interaction_range(const Params&);       the law acts across a gap up to this [m]
//   using pair_fields = tms::FieldList<F...>;             eval reads these particle fields through a
//                                                         ContactGeometryWith<F...> (tms/contact/geometry.hpp)
template <class L>
concept ContactLaw = requires { typename L::Params; typename L::State; } &&
    std::is_trivially_copyable_v<typename L::State> && std::is_default_constructible_v<typename L::State> &&
    requires(const typename L::Params& p, const geometry_of_t<L>& g, typename L::State& s) {
      { L::eval(p, g, s) } -> std::derived_from<ContactForce>;
      { L::initial_state(p, g, true) } -> std::same_as<typename L::State>;
    };

// A law that returns implicit (stiff) damping coefficients declares `static constexpr bool
// implicit_damping = true;` so the integrator solves for them; the default is explicit only.
template <class L>
constexpr bool has_implicit_damping() {
  if constexpr (requires { L::implicit_damping; }) return L::implicit_damping;
  else return false;
}

// What a law's eval returns, and whether it carries a couple (ContactForceCouple).
template <ContactLaw L>
using contact_force_t = decltype(L::eval(std::declval<const typename L::Params&>(), std::declval<const geometry_of_t<L>&>(),
                                         std::declval<typename L::State&>()));
template <class F>
inline constexpr bool has_couple_v = requires(const F& f) { { f.couple } -> std::convertible_to<Vec3>; };

// ---- interaction ranges --------------------------------------------------------------------
// By default a law or a pair heat mechanism acts on touching pairs only (overlap > 0). One that acts
// across a gap (adhesion, gap conduction) declares the largest surface gap at which it acts:
//   static double interaction_range(const Params&);   // [m], >= 0; distance - R_i - R_j up to this
// The core then calls it for every pair whose overlap exceeds -range, and lists neighbours that far
// apart (plus the skin). It must return nothing (zero force, zero heat) beyond its own range.
template <class M>
concept HasInteractionRange = requires { typename M::Params; } && requires(const typename M::Params& p) {
  { M::interaction_range(p) } -> std::convertible_to<double>;
};

// ---- thermal mechanisms --------------------------------------------------------------------
// What a surface (per-particle) mechanism sees of one particle.
struct SurfaceContext {
  double radius = 0;                    // R [m]
  double temperature = 0;               // T [K]
  double environment_temperature = 0;   // T_env(t) [K], from the furnace program
  unsigned flags = 0;                   // particle flags (tms::flag::outer, ...)
};

// A pair mechanism (conduction): static double heat_into_i(const Params&, const ContactGeometry&)
// returns the heat flow into i [W]; j receives the opposite, so the pair conserves heat exactly.
// Optional: conductance(Params, ContactGeometry) [W/K] for the explicit stability bound, and
// interaction_range(Params) for a mechanism that acts across a gap.
template <class M>
concept PairHeatMechanism = requires { typename M::Params; } &&
    requires(const typename M::Params& p, const ContactGeometry& g) {
      { M::heat_into_i(p, g) } -> std::convertible_to<double>;
    };

// A particle mechanism (radiation, convection, a volumetric source): static double heat(const Params&,
// const SurfaceContext&) returns the heat flow into the particle [W]. Optional: conductance(Params,
// SurfaceContext) [W/K], the linearised coupling to the environment, for the stability bound.
template <class M>
concept ParticleHeatMechanism = requires { typename M::Params; } &&
    requires(const typename M::Params& p, const SurfaceContext& c) {
      { M::heat(p, c) } -> std::convertible_to<double>;
    };

template <class M>
concept ThermalMechanism = PairHeatMechanism<M> || ParticleHeatMechanism<M>;

// Material properties: specific heat c_p(T) [J/(kg K)] and conductivity kappa(T) [W/(m K)], T in K,
// for one material. tms::PerMaterial<P...> (tms/thermal/properties.hpp) gives each material its own.
template <class P>
concept MaterialProperties = requires { typename P::Params; } &&
    requires(const typename P::Params& p, double T) {
      { P::heat_capacity(p, T) } -> std::convertible_to<double>;
      { P::conductivity(p, T) } -> std::convertible_to<double>;
    };

// Properties that differ by material: heat_capacity(p, material, T), conductivity(p, material, T) and
// the number of materials they describe.
template <class P>
concept PerMaterialProperties = requires { typename P::Params; { P::materials } -> std::convertible_to<int>; } &&
    requires(const typename P::Params& p, int material, double T) {
      { P::heat_capacity(p, material, T) } -> std::convertible_to<double>;
      { P::conductivity(p, material, T) } -> std::convertible_to<double>;
    };

}  // namespace tms
