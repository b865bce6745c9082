// tms/thermal/heat_model.hpp: the heat policy of a Simulation. Heat<Properties, Mechanisms...> sums
// any number of thermal mechanisms (STYLE.md: several mechanisms, one sum): pair mechanisms
// (conduction) per contact, particle mechanisms (radiation, convection, a volumetric source) per
// particle. Adding a mechanism is adding a type. NoHeat keeps every temperature where it starts.
//
// Temperatures follow eq. 11 with the real (unscaled) thermal mass: T += dt Q / (m_i c_p(T)).
// Properties: one material's (AluminaProperties, ConstantProperties, your own) or one per material
// (tms::PerMaterial<P0, P1, ...>), looked up by the particle's material id.
// Pair mechanisms act on touching pairs unless they declare an interaction range (tms/concepts.hpp);
// in a model that has one, the sum leaves the others out of every pair that does not touch.
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/detail/param_pack.hpp"

namespace tms {


template <class P, ThermalMechanism... M>
  requires(MaterialProperties<P> || PerMaterialProperties<P>)
struct Heat {
  static constexpr bool enabled = true;
  using properties = P;
  // Properties differ by material (tms::PerMaterial): c_p and kappa take the particle's material id.
  static constexpr bool per_material = PerMaterialProperties<P>;
  // Every pair mechanism says its conductance (heat_into_i = conductance x (T_j - T_i)): what heat on its
  // own clock (tms::HeatSubsteps) integrates.
  static constexpr bool pair_mechanisms_have_conductance =
      ((!PairHeatMechanism<M> || requires(const typename M::Params& q, const ContactGeometry& g) {
         { M::conductance(q, g) } -> std::convertible_to<double>;
       }) && ...);
  // Some pair mechanism acts across a gap (declares interaction_range).
  static constexpr bool has_gapped_pair_mechanisms = ((PairHeatMechanism<M> && HasInteractionRange<M>) || ...);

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

  // c_p and kappa of material 0, and of a given material.
  static TMS_HD TMS_INLINE double heat_capacity(const Params& p, double T) { return heat_capacity(p, 0, T); }
  static TMS_HD TMS_INLINE double conductivity(const Params& p, double T) { return conductivity(p, 0, T); }
  static TMS_HD TMS_INLINE double heat_capacity(const Params& p, int material, double T) {
    if constexpr (per_material) return P::heat_capacity(p.properties, material, T);
    else return (void)material, P::heat_capacity(p.properties, T);
  }
  static TMS_HD TMS_INLINE double conductivity(const Params& p, int material, double T) {
    if constexpr (per_material) return P::conductivity(p.properties, material, T);
    else return (void)material, P::conductivity(p.properties, T);
  }
  // How many materials the properties describe (1 for one material's properties).
  static constexpr int property_materials() {
    if constexpr (per_material) return P::materials;
    else return 1;
  }

  // Checks every mechanism's parameters that has a validate(Params) (throws std::invalid_argument).
  static void check_parameters(const Params& p) { check_impl(p, std::index_sequence_for<M...>{}); }

  // The largest interaction range of the pair mechanisms [m] (0: touching pairs only).
  static double pair_range(const Params& p) { return pair_range_impl(p, std::index_sequence_for<M...>{}); }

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
  // In a model with a gapped mechanism the sum runs over pairs that do not touch: the others sit those out.
  template <class X>
  static constexpr bool touching_only_in_gapped_model = has_gapped_pair_mechanisms && !HasInteractionRange<X>;
  template <class X>
  static TMS_HD TMS_INLINE double term_pair(const typename X::Params& q, const ContactGeometry& g) {
    if constexpr (!PairHeatMechanism<X>) return 0.0;
    else if constexpr (touching_only_in_gapped_model<X>) return g.overlap > 0 ? X::heat_into_i(q, g) : 0.0;
    else return X::heat_into_i(q, g);
  }
  template <class X>
  static TMS_HD TMS_INLINE double term_conductance(const typename X::Params& q, const ContactGeometry& g) {
    if constexpr (!has_conductance<X>) return 0.0;
    else if constexpr (touching_only_in_gapped_model<X>) return g.overlap > 0 ? X::conductance(q, g) : 0.0;
    else return X::conductance(q, g);
  }
  template <std::size_t... I>
  static void check_impl(const Params& p, std::index_sequence<I...>) {
    (check_one(detail::pack_get<I>(p.mechanisms)), ...);
  }
  template <class Q>
  static void check_one(const Q& q) {
    if constexpr (requires { validate(q); }) validate(q);
  }
  template <std::size_t... I>
  static double pair_range_impl(const Params& p, std::index_sequence<I...>) {
    double r = 0.0;
    ((r = std::max(r, range_of<M>(detail::pack_get<I>(p.mechanisms)))), ...);
    return r;
  }
  template <class X>
  static double range_of(const typename X::Params& q) {
    if constexpr (PairHeatMechanism<X> && HasInteractionRange<X>) return X::interaction_range(q);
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
  static constexpr bool per_material = false;
  static constexpr bool has_gapped_pair_mechanisms = false;
  static constexpr bool pair_mechanisms_have_conductance = true;
  struct Params {};
  static TMS_HD TMS_INLINE double heat_capacity(const Params&, double) { return 1.0; }
  static TMS_HD TMS_INLINE double conductivity(const Params&, double) { return 0.0; }
  static TMS_HD TMS_INLINE double heat_capacity(const Params&, int, double) { return 1.0; }
  static TMS_HD TMS_INLINE double conductivity(const Params&, int, double) { return 0.0; }
  static constexpr int property_materials() { return 1; }
  static double pair_range(const Params&) { return 0.0; }
  static TMS_HD TMS_INLINE double pair_heat(const Params&, const ContactGeometry&) { return 0.0; }
  static TMS_HD TMS_INLINE double pair_conductance(const Params&, const ContactGeometry&) { return 0.0; }
  static TMS_HD TMS_INLINE double particle_heat(const Params&, const SurfaceContext&) { return 0.0; }
  static TMS_HD TMS_INLINE double particle_conductance(const Params&, const SurfaceContext&) { return 0.0; }
};

template <class H>
concept HeatModel = requires {
  typename H::Params;
  { H::enabled } -> std::convertible_to<bool>;
  { H::has_pair_mechanisms } -> std::convertible_to<bool>;
  { H::has_particle_mechanisms } -> std::convertible_to<bool>;
  { H::per_material } -> std::convertible_to<bool>;
  { H::has_gapped_pair_mechanisms } -> std::convertible_to<bool>;
  { H::property_materials() } -> std::convertible_to<int>;
} && requires(const typename H::Params& p, const ContactGeometry& g, const SurfaceContext& c, double T, int m) {
      { H::heat_capacity(p, m, T) } -> std::convertible_to<double>;
      { H::conductivity(p, m, T) } -> std::convertible_to<double>;
      { H::pair_range(p) } -> std::convertible_to<double>;
      { H::pair_heat(p, g) } -> std::convertible_to<double>;
      { H::pair_conductance(p, g) } -> std::convertible_to<double>;
      { H::particle_heat(p, c) } -> std::convertible_to<double>;
      { H::particle_conductance(p, c) } -> std::convertible_to<double>;
    };

}  // namespace tms
