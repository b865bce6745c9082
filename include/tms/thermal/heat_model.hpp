// tms/thermal/heat_model.hpp: the heat policy of a Simulation. Heat<Properties, Mechanisms...> sums
// any number of thermal mechanisms (STYLE.md: several mechanisms, one sum): pair mechanisms
// (conduction) per contact, particle mechanisms (radiation, convection) per particle. Adding a
// mechanism is adding a type. NoHeat keeps every temperature where it starts.
//
// Temperatures follow eq. 11 with the real (unscaled) thermal mass: T += dt Q / (m_i c_p(T)).
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

#include "tms/concepts.hpp"
#include "tms/config.hpp"

namespace tms {

namespace detail {
// A trivially copyable tuple of parameter structs (std::tuple is not trivially copyable, and kernels
// copy their captures bitwise).
template <class... T>
struct ParamPack {};
template <class H, class... T>
struct ParamPack<H, T...> {
  H head{};
  ParamPack<T...> tail{};
};

template <std::size_t I, class H, class... T>
TMS_HD TMS_INLINE constexpr const auto& pack_get(const ParamPack<H, T...>& p) {
  if constexpr (I == 0) return p.head;
  else return pack_get<I - 1>(p.tail);
}
template <std::size_t I, class H, class... T>
TMS_HD TMS_INLINE constexpr auto& pack_get(ParamPack<H, T...>& p) {
  if constexpr (I == 0) return p.head;
  else return pack_get<I - 1>(p.tail);
}

template <class X, class... T>
constexpr std::size_t index_of() {
  std::size_t i = 0, found = sizeof...(T);
  ((std::is_same_v<X, T> ? (found = (found == sizeof...(T) ? i : found), ++i) : ++i), ...);
  return found;
}
}  // namespace detail

template <MaterialProperties P, ThermalMechanism... M>
struct Heat {
  static constexpr bool enabled = true;
  using properties = P;

  struct Params {
    typename P::Params properties{};
    detail::ParamPack<typename M::Params...> mechanisms{};

    // The parameters of one mechanism, by type: heat.mechanism<Radiation>().emissivity = 0.8;
    template <class X>
    auto& mechanism() {
      static_assert(detail::index_of<X, M...>() < sizeof...(M), "this Heat model has no such mechanism");
      return detail::pack_get<detail::index_of<X, M...>()>(mechanisms);
    }
    template <class X>
    const auto& mechanism() const {
      static_assert(detail::index_of<X, M...>() < sizeof...(M), "this Heat model has no such mechanism");
      return detail::pack_get<detail::index_of<X, M...>()>(mechanisms);
    }
  };

  static constexpr bool has_pair_mechanisms = (PairHeatMechanism<M> || ...);
  static constexpr bool has_particle_mechanisms = (ParticleHeatMechanism<M> || ...);

  static TMS_HD TMS_INLINE double heat_capacity(const Params& p, double T) { return P::heat_capacity(p.properties, T); }
  static TMS_HD TMS_INLINE double conductivity(const Params& p, double T) { return P::conductivity(p.properties, T); }

  // Sum of the pair mechanisms: heat flow into i [W].
  static TMS_HD TMS_INLINE double pair_heat(const Params& p, const ContactGeometry& g) {
    return pair_heat_impl(p, g, std::index_sequence_for<M...>{});
  }
  // Sum of the pair mechanisms' conductances G_ij [W/K] (for the stability limit).
  static TMS_HD TMS_INLINE double pair_conductance(const Params& p, const ContactGeometry& g) {
    return conductance_impl(p, g, std::index_sequence_for<M...>{});
  }
  // Sum of the particle mechanisms' conductances to the furnace [W/K] (for the stability limit).
  static TMS_HD TMS_INLINE double particle_conductance(const Params& p, const SurfaceContext& c) {
    return particle_conductance_impl(p, c, std::index_sequence_for<M...>{});
  }
  // Sum of the particle mechanisms: heat flow into the particle [W].
  static TMS_HD TMS_INLINE double particle_heat(const Params& p, const SurfaceContext& c) {
    return particle_heat_impl(p, c, std::index_sequence_for<M...>{});
  }

 private:
  template <class X>
  static constexpr bool has_conductance = requires(const typename X::Params& q, const ContactGeometry& g) {
    { X::conductance(q, g) } -> std::convertible_to<double>;
  };
  template <std::size_t... I>
  static TMS_HD TMS_INLINE double pair_heat_impl(const Params& p, const ContactGeometry& g, std::index_sequence<I...>) {
    double q = 0.0;
    ((q += term_pair<M>(detail::pack_get<I>(p.mechanisms), g)), ...);
    return q;
  }
  template <std::size_t... I>
  static TMS_HD TMS_INLINE double conductance_impl(const Params& p, const ContactGeometry& g, std::index_sequence<I...>) {
    double q = 0.0;
    ((q += term_conductance<M>(detail::pack_get<I>(p.mechanisms), g)), ...);
    return q;
  }
  template <class X>
  static constexpr bool has_surface_conductance = requires(const typename X::Params& q, const SurfaceContext& c) {
    { X::conductance(q, c) } -> std::convertible_to<double>;
  };
  template <std::size_t... I>
  static TMS_HD TMS_INLINE double particle_conductance_impl(const Params& p, const SurfaceContext& c, std::index_sequence<I...>) {
    double g = 0.0;
    ((g += term_surface_conductance<M>(detail::pack_get<I>(p.mechanisms), c)), ...);
    return g;
  }
  template <class X>
  static TMS_HD TMS_INLINE double term_surface_conductance(const typename X::Params& q, const SurfaceContext& c) {
    if constexpr (ParticleHeatMechanism<X> && has_surface_conductance<X>) return X::conductance(q, c);
    else return 0.0;
  }
  template <std::size_t... I>
  static TMS_HD TMS_INLINE double particle_heat_impl(const Params& p, const SurfaceContext& c, std::index_sequence<I...>) {
    double q = 0.0;
    ((q += term_particle<M>(detail::pack_get<I>(p.mechanisms), c)), ...);
    return q;
  }
  template <class X>
  static TMS_HD TMS_INLINE double term_pair(const typename X::Params& q, const ContactGeometry& g) {
    if constexpr (PairHeatMechanism<X>) return X::heat_into_i(q, g);
    else return 0.0;
  }
  template <class X>
  static TMS_HD TMS_INLINE double term_conductance(const typename X::Params& q, const ContactGeometry& g) {
    if constexpr (has_conductance<X>) return X::conductance(q, g);
    else return 0.0;
  }
  template <class X>
  static TMS_HD TMS_INLINE double term_particle(const typename X::Params& q, const SurfaceContext& c) {
    if constexpr (ParticleHeatMechanism<X>) return X::heat(q, c);
    else return 0.0;
  }
};

// Temperatures stay as given (mechanics only, or temperatures imposed by the caller).
struct NoHeat {
  static constexpr bool enabled = false;
  static constexpr bool has_pair_mechanisms = false;
  static constexpr bool has_particle_mechanisms = false;
  struct Params {};
  static TMS_HD TMS_INLINE double heat_capacity(const Params&, double) { return 1.0; }
  static TMS_HD TMS_INLINE double conductivity(const Params&, double) { return 0.0; }
  static TMS_HD TMS_INLINE double pair_heat(const Params&, const ContactGeometry&) { return 0.0; }
  static TMS_HD TMS_INLINE double pair_conductance(const Params&, const ContactGeometry&) { return 0.0; }
  static TMS_HD TMS_INLINE double particle_heat(const Params&, const SurfaceContext&) { return 0.0; }
  static TMS_HD TMS_INLINE double particle_conductance(const Params&, const SurfaceContext&) { return 0.0; }
};

template <class H>
concept HeatModel = requires { typename H::Params; { H::enabled } -> std::convertible_to<bool>; } &&
    requires(const typename H::Params& p, const ContactGeometry& g, const SurfaceContext& c, double T) {
      { H::heat_capacity(p, T) } -> std::convertible_to<double>;
      { H::conductivity(p, T) } -> std::convertible_to<double>;
      { H::pair_heat(p, g) } -> std::convertible_to<double>;
      { H::pair_conductance(p, g) } -> std::convertible_to<double>;
      { H::particle_heat(p, c) } -> std::convertible_to<double>;
      { H::particle_conductance(p, c) } -> std::convertible_to<double>;
    };

}  // namespace tms
