// tms/thermal/properties.hpp: material property policies, c_p(T) [J/(kg K)] and kappa(T) [W/(m K)]
// with T in kelvin. Any struct with a nested Params and these two static functions satisfies
// tms::MaterialProperties, so a user can supply their own correlations.
#pragma once

#include <cmath>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/detail/param_pack.hpp"

namespace tms {

// Dense alumina (Al2O3), the paper's correlations (1) and (2), MODEL.md 4. They are written in °C;
// the conversion happens here, at the edge, so the rest of tms sees kelvin only.
// At 25 °C: c_p = 767 J/(kg K), kappa = 32.9 W/(m K).
struct AluminaProperties {
  struct Params {};  // the correlations have no free parameters

  static constexpr double celsius_offset = 273.15;  // [K]

  // c_p(T) = 1117 + 0.14 T - 411 exp(-0.006 T), T in °C (eq. 1)
  static TMS_HD TMS_INLINE double heat_capacity(const Params&, double temperature) {
    const double t = temperature - celsius_offset;
    return 1117.0 + 0.14 * t - 411.0 * std::exp(-0.006 * t);
  }
  // kappa(T) = 5.85 + 15360 exp(-0.002 T) / (T + 516), T in °C (eq. 2)
  static TMS_HD TMS_INLINE double conductivity(const Params&, double temperature) {
    const double t = temperature - celsius_offset;
    return 5.85 + 15360.0 * std::exp(-0.002 * t) / (t + 516.0);
  }
};

// Temperature-independent properties: what the closed-form tests use, and a quick first model.
struct ConstantProperties {
  struct Params {
    double heat_capacity = 767.0;  // c_p [J/(kg K)] (alumina at 25 °C, eq. 1)
    double conductivity = 32.9;    // kappa [W/(m K)] (alumina at 25 °C, eq. 2)
  };
  static TMS_HD TMS_INLINE double heat_capacity(const Params& p, double) { return p.heat_capacity; }
  static TMS_HD TMS_INLINE double conductivity(const Params& p, double) { return p.conductivity; }
};

// Each material its own properties (a mixture of powders): material m uses the m-th policy. The
// particle's material id selects them (ParticleSet::material); ids beyond the list are refused when
// the Simulation is made. Example: tms::PerMaterial<tms::AluminaProperties, tms::ConstantProperties>,
// with heat.properties.material<1>().heat_capacity = 450.
template <MaterialProperties... P>
struct PerMaterial {
  static_assert(sizeof...(P) >= 1, "tms::PerMaterial needs the properties of at least one material");
  static constexpr int materials = static_cast<int>(sizeof...(P));
  struct Params {
    detail::ParamPack<typename P::Params...> each{};
    template <int M>
    auto& material() { return detail::pack_get<M>(each); }
    template <int M>
    const auto& material() const { return detail::pack_get<M>(each); }
  };
  static TMS_HD TMS_INLINE double heat_capacity(const Params& p, int material, double T) {
    return heat_capacity_of<0, P...>(p, material, T);
  }
  static TMS_HD TMS_INLINE double conductivity(const Params& p, int material, double T) {
    return conductivity_of<0, P...>(p, material, T);
  }

 private:
  template <int I, class Q, class... Rest>
  static TMS_HD TMS_INLINE double heat_capacity_of(const Params& p, int material, double T) {
    if constexpr (sizeof...(Rest) == 0) return Q::heat_capacity(detail::pack_get<I>(p.each), T);
    else return material == I ? Q::heat_capacity(detail::pack_get<I>(p.each), T) : heat_capacity_of<I + 1, Rest...>(p, material, T);
  }
  template <int I, class Q, class... Rest>
  static TMS_HD TMS_INLINE double conductivity_of(const Params& p, int material, double T) {
    if constexpr (sizeof...(Rest) == 0) return Q::conductivity(detail::pack_get<I>(p.each), T);
    else return material == I ? Q::conductivity(detail::pack_get<I>(p.each), T) : conductivity_of<I + 1, Rest...>(p, material, T);
  }
};

static_assert(MaterialProperties<AluminaProperties>, "AluminaProperties must satisfy tms::MaterialProperties");
static_assert(MaterialProperties<ConstantProperties>, "ConstantProperties must satisfy tms::MaterialProperties");
static_assert(PerMaterialProperties<PerMaterial<AluminaProperties, ConstantProperties>>,
              "PerMaterial must satisfy tms::PerMaterialProperties");

}  // namespace tms
