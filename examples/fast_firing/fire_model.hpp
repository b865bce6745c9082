// fire_model.hpp: the model tms-fire runs, built from a resolved scenario: the built-in default
// scenario, the policies (TmsContact<>, Heat<Props, Conduction, Radiation, Convection>), their
// parameters, the furnace program and the checkpoint signature. No toml++ (nvcc compiles this).
#pragma once

#include <string>
#include <type_traits>

#include <tms/contact/tms_law.hpp>
#include <tms/io/checkpoint.hpp>
#include <tms/io/scenario.hpp>
#include <tms/thermal/conduction.hpp>
#include <tms/thermal/convection.hpp>
#include <tms/thermal/furnace.hpp>
#include <tms/thermal/heat_model.hpp>
#include <tms/thermal/properties.hpp>
#include <tms/thermal/radiation.hpp>

#include "fire_options.hpp"

namespace fire {

// The built-in default: a scaled-down 1350 °C instantaneous firing of a 3 um Al2O3 cylinder (about
// 3000 particles; smaller cylinders do not pack to 0.62) standing for a 10 mm sample (S_a = 3e-4,
// S_l = 9e-8), with dt = 10 ms: the thermal limit min C/sum G is about 50 ms at the start (S_l is small)
// and the elastic limit about 19 ms at S_m = 1.8e19 (the report at the start says so). 300 s of furnace
// time = 30,000 steps. docs/fast_firing.md says why these numbers.
inline tms::Scenario default_scenario() {
  tms::Scenario s;
  s.sample.diameter = 3e-6;
  s.sample.height = 3e-6;
  s.scaling.experimental_diameter = 10e-3;
  s.furnace.hold_temperature = 1623.15;
  s.furnace.hold_time = 300;
  s.time.time_step = 1e-2;
  s.output.series_interval = 1.0;
  s.output.profile_times = {10, 30, 60, 120, 180, 240};
  s.output.vtu_interval = 30;
  s.output.checkpoint_interval = 60;
  s.output.probe_count = 5;
  return s;
}

template <class Props>
using HeatModel = tms::Heat<Props, tms::Conduction, tms::Radiation, tms::Convection>;
// Heat on its own clock (tms/thermal/heat_integration.hpp): as many explicit sub-steps per step as its
// stability needs, at most 32 (a run that needs more has a mis-set S_l or S_a, or too long a step). One
// sub-step is the explicit update bit for bit, so a step below the heat limit gives the same results as
// the in-pass update.
using HeatIntegration = tms::HeatSubsteps<32>;
using Law = tms::TmsContact<>;
using State = Law::State;
// The thermal properties of a body of one powder (Props) or of two (Powders = 2: each its own, from
// the same correlations or constants).
template <class Props, int Powders>
using PropertiesOf = std::conditional_t<Powders == 1, Props, tms::PerMaterial<Props, Props>>;

// The TMS law for a pair of materials with these elastic constants (and friction mu), and the
// scenario's others.
inline Law::Params make_law(const tms::Scenario& s, double E_i, double nu_i, double E_j, double nu_j, double mu) {
  Law::Params p = Law::make(s.material.youngs_modulus, s.material.poisson_ratio, s.contact.restitution, s.contact.friction,
                            s.sintering.minimum_temperature, s.sintering.max_neck_ratio);
  p.elastic = tms::HertzMindlin::make(E_i, nu_i, E_j, nu_j, s.contact.restitution, mu);
  p.repulsion = tms::HertzRepulsion::make(p.elastic, s.sintering.max_neck_ratio);
  auto& k = p.sintering;
  k.alpha = s.sintering.alpha;
  k.beta = s.sintering.beta;
  k.surface_energy = s.sintering.surface_energy;
  k.slip_viscosity = s.sintering.slip_viscosity;
  k.atomic_volume = s.sintering.atomic_volume;
  k.boundary_diffusivity = s.sintering.boundary_diffusivity;
  k.activation_energy = s.sintering.activation_energy;
  tms::validate(p);
  return p;
}
inline Law::Params make_law(const tms::Scenario& s, double E_i, double nu_i, double E_j, double nu_j) {
  return make_law(s, E_i, nu_i, E_j, nu_j, s.contact.friction);
}
inline Law::Params make_law(const tms::Scenario& s) {
  return make_law(s, s.material.youngs_modulus, s.material.poisson_ratio, s.material.youngs_modulus, s.material.poisson_ratio);
}
// Every pair of the body's powders (PairTable, tms/core/materials.hpp): [material] is powder 0,
// [powder2] powder 1; a mixed pair has the mixed E* and G*.
template <int Powders>
tms::PairTable<Law::Params, Powders> make_laws(const tms::Scenario& s) {
  if constexpr (Powders == 1) {
    return make_law(s);
  } else {
    const double E[2] = {s.material.youngs_modulus, s.powder2.youngs_modulus};
    const double nu[2] = {s.material.poisson_ratio, s.powder2.poisson_ratio};
    return tms::PairTable<Law::Params, Powders>::mixed([&](int a, int b) { return make_law(s, E[a], nu[a], E[b], nu[b]); });
  }
}

template <class Props, int Powders = 1>
typename HeatModel<PropertiesOf<Props, Powders>>::Params make_heat(const tms::Scenario& s,
                                                                   const tms::Scenario::ThermalScaling& scaling) {
  typename HeatModel<PropertiesOf<Props, Powders>>::Params h;
  if constexpr (std::is_same_v<Props, tms::ConstantProperties>) {
    if constexpr (Powders == 1) {
      h.properties = {s.material.heat_capacity, s.material.conductivity};
    } else {
      h.properties.template material<0>() = {s.material.heat_capacity, s.material.conductivity};
      h.properties.template material<1>() = {s.powder2.heat_capacity, s.powder2.conductivity};
    }
  }
  auto& c = h.template mechanism<tms::Conduction>();
  c.length_scaling = scaling.length;
  c.minimum_factor = s.heat.resistivity_minimum;
  c.lambda_min = s.heat.lambda_min;
  c.lambda_max = s.heat.lambda_max;
  c.normalising_length_factor = s.heat.normalising_length_factor;
  auto& r = h.template mechanism<tms::Radiation>();
  r.emissivity = s.heat.emissivity;
  r.stefan_boltzmann = s.heat.stefan_boltzmann;
  r.area_scaling = scaling.area;
  auto& v = h.template mechanism<tms::Convection>();
  v.heat_transfer_coefficient = s.heat.convection_coefficient;
  v.area_scaling = scaling.area;
  tms::validate(c);
  tms::validate(r);
  tms::validate(v);
  return h;
}

inline tms::FurnaceProgram make_furnace(const tms::Scenario& s) {
  const auto& f = s.furnace;
  return f.heating_rate > 0 ? tms::FurnaceProgram::constant_rate(f.heating_rate, f.hold_temperature, f.hold_time, f.initial_temperature)
                            : tms::FurnaceProgram::instantaneous(f.hold_temperature, f.hold_time, f.initial_temperature);
}

// What a checkpoint must have been written by: this program, these policies and this resolved scenario
// (`resolved` is scenario.resolved.toml's text). The scenario's hash comes first, so that even a
// shortened message shows where two signatures differ.
inline std::string signature(const std::string& resolved) {
  return std::string("tms-fire ") + version + " scenario " + std::to_string(tms::detail::fnv1a(resolved.data(), resolved.size())) +
         " TmsContact<HertzMindlin,ParhamiMcMeeking,HertzRepulsion,TemperatureSelector> Heat<Conduction,Radiation,Convection>";
}

}  // namespace fire
