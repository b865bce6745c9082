// fire_app.hpp: the simulation part of tms-fire (MODEL.md 6-9), templated on the backend: make the
// green body, fire it in the furnace and write every output (docs/fast_firing.md lists them), for a
// scenario already resolved. No toml++ here, so nvcc compiles it (run_cuda.cu); resolving the scenario
// from files and --set, and fire::run, are in fire_run.hpp (host only). main.cpp parses the command line.
//
// Determinism: every output happens at a step count fixed by the scenario, and the application's own
// state (the series so far, the initial sample size, the snapshot list) travels in the checkpoint, so
// `--resume DIR` continues bit-identically to an uninterrupted run.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>
#include <tms/analysis/contact_sums.hpp>
#include <tms/analysis/density.hpp>
#include <tms/analysis/necks.hpp>
#include <tms/analysis/particle_sums.hpp>
#include <tms/analysis/profiles.hpp>
#include <tms/analysis/shrinkage.hpp>
#include <tms/contact/regime.hpp>
#include <tms/contact/timescales.hpp>
#include <tms/contact/tms_law.hpp>
#include <tms/io/atomic_file.hpp>
#include <tms/io/background_writer.hpp>
#include <tms/io/checkpoint.hpp>
#include <tms/io/particle_csv.hpp>
#include <tms/io/scenario.hpp>
#include <tms/io/vtk.hpp>
#include <tms/sample/defects.hpp>
#include <tms/sample/outer_layer.hpp>
#include <tms/sample/packing.hpp>
#include <tms/thermal/conduction.hpp>
#include <tms/thermal/convection.hpp>
#include <tms/thermal/furnace.hpp>
#include <tms/thermal/properties.hpp>
#include <tms/thermal/radiation.hpp>

#include "fire_options.hpp"

namespace fire {

// The built-in default: a scaled-down 1350 °C instantaneous firing of a 3 um Al2O3 cylinder (about
// 3000 particles; smaller cylinders do not pack to 0.62) standing for a 10 mm sample (S_a = 3e-4,
// S_l = 9e-8), with dt = 10 ms: the thermal limit min C/sum G is about 80 ms at the start (S_l is small)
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

inline std::atomic<int> interrupt_requested{0};
extern "C" inline void on_sigint(int) { interrupt_requested.store(1); }

namespace detail {

// ---- small serialisation for the application state in the checkpoint blob ----------------------
struct Blob {
  std::string bytes;
  std::size_t pos = 0;
  void put(double v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void put(std::uint64_t v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void put(const std::string& s) {
    put(std::uint64_t{s.size()});
    bytes += s;
  }
  void need(std::size_t n) const {
    if (bytes.size() - pos < n) throw std::runtime_error("checkpoint: application state is truncated");
  }
  double get_double() {
    need(8);
    double v;
    std::memcpy(&v, bytes.data() + pos, 8);
    pos += 8;
    return v;
  }
  std::uint64_t get_u64() {
    need(8);
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + pos, 8);
    pos += 8;
    return v;
  }
  std::string get_string() {
    const std::uint64_t n = get_u64();
    need(n);
    std::string s = bytes.substr(pos, n);
    pos += n;
    return s;
  }
};

inline std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
inline std::string g(double v) { return fmt("%.10g", v); }

inline std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

// Where scripts/plot_fire.py is: beside the source tree of this binary (build/bin/../../scripts) or
// installed (bin/../share/tms/scripts).
inline std::filesystem::path find_plot_script() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::filesystem::path> candidates;
  if (!ec) {
    candidates.push_back(exe.parent_path() / "../../scripts/plot_fire.py");
    candidates.push_back(exe.parent_path() / "../share/tms/scripts/plot_fire.py");
  }
  candidates.push_back("scripts/plot_fire.py");
  for (const auto& c : candidates)
    if (std::filesystem::exists(c, ec)) return std::filesystem::weakly_canonical(c, ec);
  return {};
}

inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace detail

// Everything derived from the scenario before the run.
struct Derived {
  std::size_t particles = 0, outer = 0, pores = 0;
  bool estimated = false;       // dry run of a generated sample: counts estimated, not generated
  double numerical_diameter = 0;
  double area_scaling = 0, length_scaling = 0;
  double unscaled_radius = 0, mean_radius = 0, green_overlap = 0, thermal_limit = 0;
  std::size_t total_steps = 0;
  std::string time_scales;
};

// What the time-scale report (tms/contact/timescales.hpp) needs from a scenario and its derived numbers.
inline tms::TimeScaleInput time_scale_input(const tms::Scenario& sc, const Derived& d, double dt) {
  tms::TimeScaleInput in;
  in.radius = d.mean_radius;
  in.density = sc.material.density;
  in.mass_scale = sc.scaling.mass_scale;
  in.time_step = dt;
  in.temperature = sc.furnace.hold_temperature;
  in.green_overlap = d.green_overlap;
  in.thermal_limit = std::isfinite(d.thermal_limit) ? d.thermal_limit : 0.0;
  return in;
}

template <class Props>
using HeatModel = tms::Heat<Props, tms::Conduction, tms::Radiation, tms::Convection>;
using Law = tms::TmsContact<>;
using State = Law::State;

inline Law::Params make_law(const tms::Scenario& s) {
  Law::Params p = Law::make(s.material.youngs_modulus, s.material.poisson_ratio, s.contact.restitution, s.contact.friction,
                            s.sintering.minimum_temperature, s.sintering.max_neck_ratio);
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

template <class Props>
typename HeatModel<Props>::Params make_heat(const tms::Scenario& s, double S_a, double S_l) {
  typename HeatModel<Props>::Params h;
  if constexpr (std::is_same_v<Props, tms::ConstantProperties>) {
    h.properties.heat_capacity = s.material.heat_capacity;
    h.properties.conductivity = s.material.conductivity;
  }
  auto& c = h.template mechanism<tms::Conduction>();
  c.length_scaling = S_l;
  c.minimum_factor = s.heat.resistivity_minimum;
  c.lambda_min = s.heat.lambda_min;
  c.lambda_max = s.heat.lambda_max;
  c.normalising_length_factor = s.heat.normalising_length_factor;
  auto& r = h.template mechanism<tms::Radiation>();
  r.emissivity = s.heat.emissivity;
  r.stefan_boltzmann = s.heat.stefan_boltzmann;
  r.area_scaling = S_a;
  auto& v = h.template mechanism<tms::Convection>();
  v.heat_transfer_coefficient = s.heat.convection_coefficient;
  v.area_scaling = S_a;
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

// The green body: generated or read, with defects and the outer layer, at T_0.
struct GreenBody {
  tms::ParticleSet particles;
  std::vector<tms::Pore> pores;
  tms::Cylinder cylinder;
  double unscaled_radius = 0;
  std::string report;
};

template <class B>
GreenBody make_green_body(const B& backend, const tms::Scenario& s) {
  GreenBody gb;
  std::ostringstream rep;
  const auto& a = s.sample;
  if (a.source == "file") {
    gb.particles = tms::io::read_particle_csv(a.file, s.furnace.initial_temperature);
    if (gb.particles.size() < 2) throw std::runtime_error(a.file + ": needs at least 2 particles");
    double mean = 0;
    for (double r : gb.particles.radius) mean += r;
    mean /= static_cast<double>(gb.particles.size());
    gb.unscaled_radius = mean / a.radius_scale;
    rep << "read " << gb.particles.size() << " particles from " << a.file << "\n";
  } else {
    tms::PackingSpec spec;
    spec.container = tms::Container::cylinder(0.5 * a.diameter, a.height);
    spec.radius = a.particle_radius;
    spec.packing_fraction = a.packing_fraction;
    spec.radius_scale = a.radius_scale;
    if (a.relax_overlap > 0) spec.max_overlap = a.relax_overlap;
    spec.seed = static_cast<std::uint64_t>(a.seed);
    tms::PackingReport pr;
    const auto t0 = std::chrono::steady_clock::now();
    gb.particles = tms::generate_packing(backend, spec, &pr);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    gb.unscaled_radius = a.particle_radius;
    rep << "generated " << pr.particles << " particles in " << detail::fmt("%.1f", wall) << " s (" << pr.iterations
        << " iterations): packing fraction " << detail::fmt("%.4f", pr.packing_fraction) << ", largest overlap "
        << detail::fmt("%.4f", 100 * pr.max_overlap_scaled) << " % of the diameter\n";
  }
  gb.particles.complete(s.furnace.initial_temperature);
  for (auto& T : gb.particles.temperature) T = s.furnace.initial_temperature;
  for (auto& f : gb.particles.flags) f &= ~(tms::flag::outer | tms::flag::defect);
  double cx = 0, cy = 0;
  for (const auto& x : gb.particles.position) cx += x.x, cy += x.y;
  cx /= static_cast<double>(gb.particles.size()), cy /= static_cast<double>(gb.particles.size());
  if (a.defect_count > 0) {
    const tms::Cylinder c0 = tms::bounding_cylinder(gb.particles, cx, cy);
    tms::DefectSpec d;
    d.container = tms::Container::cylinder(c0.radius, c0.height);
    d.count = static_cast<std::size_t>(a.defect_count);
    d.min_radius = a.defect_radius_min;
    d.max_radius = a.defect_radius_max;
    d.seed = static_cast<std::uint64_t>(a.defect_seed);
    if (std::abs(cx) > 0.05 * c0.radius || std::abs(cy) > 0.05 * c0.radius || std::abs(c0.centre.z - 0.5 * c0.height) > 0.05 * c0.height)
      throw std::runtime_error("[sample] defect_count > 0 needs the sample's cylinder axis at x = y = 0 and its base at z = 0 "
                               "(as generated samples are)");
    const tms::DefectReport dr = tms::add_defects(gb.particles, d);
    gb.pores = dr.pores;
    rep << "defects: " << dr.pores.size() << " pores removed " << dr.removed << " particles (porosity added "
        << detail::fmt("%.4f", dr.porosity_added) << "), " << dr.flagged << " flagged\n";
    if (gb.particles.size() < 2) throw std::runtime_error("[sample] the defects removed (almost) every particle");
  }
  gb.cylinder = tms::bounding_cylinder(gb.particles, cx, cy);
  const tms::OuterLayerReport orep = a.outer_layer == "shell" ? tms::mark_surface_shell(gb.particles, gb.cylinder)
                                                              : tms::mark_outer_layer(gb.particles, gb.cylinder, gb.unscaled_radius);
  rep << "outer layer (" << a.outer_layer << " rule): " << orep.outer << " particles (side " << orep.side << ", bases "
      << orep.base << ")\n";
  gb.report = rep.str();
  return gb;
}

// Host-side measurements of one configuration.
struct Observation {
  double time = 0, furnace = 0, centre = 0, surface = 0, mean = 0;
  double density_bulk = 0, density_local = 0, density_neck = 0, rate = 0;
  double coordination = 0, neck_ratio = 0, radial = 0, axial = 0;
  tms::RegimeCounts regimes;
  double kinetic = 0;
  tms::SampleDimensions dims;
};

inline const char* series_header =
    "time_s,furnace_K,centre_K,surface_K,mean_K,relative_density_bulk,relative_density_local,relative_density_neck,"
    "densification_rate_per_s,coordination,neck_ratio,radial_shrinkage,axial_shrinkage,contacts_elastic,"
    "contacts_sintering,contacts_repulsion,kinetic_energy_J,diameter_m,height_m\n";

// The run's state besides the simulation: what goes into the checkpoint blob.
struct RunState {
  tms::SampleDimensions initial;
  double initial_density = 0;  // rho_0: solid volume / V_0
  double last_density = 0, last_time = -1;
  std::string series, profiles, histograms, section, defects;  // rows so far
  std::vector<tms::PvdEntry> snapshots;
  std::vector<tms::Pore> pores;

  std::string serialise() const {
    detail::Blob b;
    b.put(initial.centre.x), b.put(initial.centre.y), b.put(initial.centre.z);
    b.put(initial.diameter), b.put(initial.height), b.put(initial.volume);
    b.put(initial_density), b.put(last_density), b.put(last_time);
    b.put(series), b.put(profiles), b.put(histograms), b.put(section), b.put(defects);
    b.put(std::uint64_t{snapshots.size()});
    for (const auto& e : snapshots) b.put(e.time), b.put(e.file);
    b.put(std::uint64_t{pores.size()});
    for (const auto& p : pores) b.put(p.centre.x), b.put(p.centre.y), b.put(p.centre.z), b.put(p.radius);
    return b.bytes;
  }
  void deserialise(const std::string& bytes) {
    detail::Blob b{bytes, 0};
    initial.centre.x = b.get_double(), initial.centre.y = b.get_double(), initial.centre.z = b.get_double();
    initial.diameter = b.get_double(), initial.height = b.get_double(), initial.volume = b.get_double();
    initial_density = b.get_double(), last_density = b.get_double(), last_time = b.get_double();
    series = b.get_string(), profiles = b.get_string(), histograms = b.get_string(), section = b.get_string();
    defects = b.get_string();
    snapshots.resize(b.get_u64());
    for (auto& e : snapshots) e.time = b.get_double(), e.file = b.get_string();
    pores.resize(b.get_u64());
    for (auto& p : pores) p.centre.x = b.get_double(), p.centre.y = b.get_double(), p.centre.z = b.get_double(), p.radius = b.get_double();
  }
};

// One series row, reduced on the simulation's backend (contact_sums.hpp, particle_sums.hpp): a series
// row at a million particles downloads neither the particles nor the contact list, only scalars.
template <class Sim>
Observation observe(const Sim& sim, const RunState& st, double time, double furnace, double R0) {
  Observation o;
  o.time = time;
  o.furnace = furnace;
  o.kinetic = sim.kinetic_energy();
  o.dims = tms::sample_dimensions(sim);
  o.centre = tms::probe_average_temperature(sim, o.dims.centre, 2.0 * R0);
  // no particle near the centre (a pore there): the nearest one's
  if (!std::isfinite(o.centre)) o.centre = tms::nearest_particle_temperature(sim, o.dims.centre);
  const tms::TemperatureSums ts = tms::temperature_sums(sim);
  o.mean = ts.mean;
  o.surface = ts.outer_mean;
  const tms::ContactSums cs = tms::contact_sums(sim);
  const tms::NeckStatistics ns = cs.necks();
  o.coordination = ns.mean_coordination;
  o.neck_ratio = ns.mean_neck_ratio;
  o.density_bulk = tms::bulk_relative_density(st.initial_density, st.initial.volume, o.dims.volume);
  o.density_neck = tms::neck_relative_density(st.initial_density, ns.mean_neck_ratio_squared);
  o.density_local = tms::local_solid_fraction(sim, o.dims.centre, 0.25 * o.dims.diameter);
  o.rate = st.last_time >= 0 && time > st.last_time ? (o.density_bulk - st.last_density) / (time - st.last_time) : 0.0;
  o.radial = tms::radial_shrinkage(st.initial, o.dims);
  o.axial = tms::axial_shrinkage(st.initial, o.dims);
  o.regimes = cs.regimes;
  return o;
}

inline std::string series_row(const Observation& o) {
  using detail::g;
  std::string r = g(o.time) + "," + g(o.furnace) + "," + g(o.centre) + "," + g(o.surface) + "," + g(o.mean) + "," +
                  g(o.density_bulk) + "," + g(o.density_local) + "," + g(o.density_neck) + "," + g(o.rate) + "," +
                  g(o.coordination) + "," + g(o.neck_ratio) + "," + g(o.radial) + "," + g(o.axial) + "," +
                  std::to_string(o.regimes.elastic) + "," + std::to_string(o.regimes.sintering) + "," +
                  std::to_string(o.regimes.sintering_repulsion) + "," + g(o.kinetic) + "," + g(o.dims.diameter) + "," +
                  g(o.dims.height) + "\n";
  return r;
}

// The number of steps nearest to a time (outputs happen at whole steps).
inline std::size_t steps_for(double time, double dt) { return static_cast<std::size_t>(std::llround(time / dt)); }

inline std::string signature(const std::string& resolved_toml) {
  return std::string("tms-fire ") + version + " TmsContact<HertzMindlin,ParhamiMcMeeking,HertzRepulsion,TemperatureSelector> " +
         "Heat<Conduction,Radiation,Convection> scenario " +
         std::to_string(tms::detail::fnv1a(resolved_toml.data(), resolved_toml.size()));
}

// `resolved` is the scenario as TOML (tms::scenario_to_toml(sc)): printed by the dry run, written as
// scenario.resolved.toml and hashed into the checkpoint signature.
template <class B, class Props>
int run_with(const B& backend, const Options& opt, const tms::Scenario& sc, const std::string& resolved) {
  using Sim = tms::Simulation<B, Law, HeatModel<Props>>;
  std::ostream& out = *opt.out;
  std::ostream& err = *opt.err;
  const bool resuming = !opt.resume_dir.empty();
  const std::filesystem::path dir = resuming ? std::filesystem::path(opt.resume_dir) : std::filesystem::path(opt.out_dir);
  const Law::Params law = make_law(sc);
  const tms::FurnaceProgram furnace = make_furnace(sc);
  const double dt = sc.time.time_step;
  Derived d;
  d.total_steps = steps_for(sc.total_time(), dt);

  // ---- dry run: estimates without generating ------------------------------------------------------
  if (opt.dry_run) {
    d.estimated = sc.sample.source == "generate";
    double R0 = sc.sample.particle_radius;
    if (d.estimated) {
      const double Rs = R0 * sc.sample.radius_scale;
      const double V = 0.25 * std::numbers::pi * sc.sample.diameter * sc.sample.diameter * sc.sample.height;
      d.particles = static_cast<std::size_t>(std::llround(sc.sample.packing_fraction * V / tms::sphere_volume(Rs)));
      tms::Cylinder c{{0, 0, 0}, 0.5 * sc.sample.diameter, sc.sample.height};
      d.outer = sc.sample.outer_layer == "paper" ? tms::outer_layer_count(c, R0) : 0;
      d.numerical_diameter = sc.sample.diameter;
      d.mean_radius = Rs;
      d.green_overlap = 2.0 * Rs * (sc.sample.radius_scale - 1.0 + (sc.sample.relax_overlap > 0 ? sc.sample.relax_overlap : 1e-4)) /
                        sc.sample.radius_scale;
    } else {
      const GreenBody gb = make_green_body(backend, sc);
      d.particles = gb.particles.size();
      for (auto f : gb.particles.flags) d.outer += (f & tms::flag::outer) != 0;
      d.numerical_diameter = 2.0 * gb.cylinder.radius;
      for (double r : gb.particles.radius) d.mean_radius += r;
      d.mean_radius /= static_cast<double>(d.particles);
      d.green_overlap = 0.03 * d.mean_radius;
      R0 = gb.unscaled_radius;
    }
    d.area_scaling = sc.scaling.area_scaling > 0 ? sc.scaling.area_scaling : d.numerical_diameter / sc.scaling.experimental_diameter;
    const double ratio = d.numerical_diameter / sc.scaling.experimental_diameter;
    d.length_scaling = sc.scaling.length_scaling > 0 ? sc.scaling.length_scaling : ratio * ratio;
    // thermal limit estimate: C / (z G) with z = 6 green contacts at the green neck, kappa(T_0)
    {
      const auto heat = make_heat<Props>(sc, d.area_scaling, d.length_scaling);
      const double T0 = sc.furnace.initial_temperature;
      const double C = sc.material.density * tms::sphere_volume(d.mean_radius) * Props::heat_capacity(heat.properties, T0);
      tms::ContactGeometry geo;
      geo.overlap = d.green_overlap;
      geo.effective_radius = 0.5 * d.mean_radius;
      geo.conductivity_i = geo.conductivity_j = Props::conductivity(heat.properties, T0);
      const double G = tms::Conduction::conductance(heat.template mechanism<tms::Conduction>(), geo);
      d.thermal_limit = C / (6.0 * G);
    }
    out << resolved << "\n# ---- derived (dry run" << (d.estimated ? "; counts estimated, not generated" : "") << ") ----\n";
    out << "# particles N                " << d.particles << "\n# outer layer N_outer        " << d.outer << "\n";
    out << "# numerical diameter d_num   " << detail::g(d.numerical_diameter) << " m\n";
    out << "# S_a                        " << detail::g(d.area_scaling) << "\n# S_l                        "
        << detail::g(d.length_scaling) << "\n";
    out << "# steps                      " << d.total_steps << " of " << detail::g(dt) << " s to t = " << detail::g(sc.total_time()) << " s\n";
    out << "# thermal limit (estimate)   " << detail::g(d.thermal_limit) << " s (green, cold, z = 6)\n";
    const tms::TimeScaleInput in = time_scale_input(sc, d, dt);
    try {
      const auto ts = tms::time_scales(law, in);
      std::istringstream lines(ts.text);
      for (std::string l; std::getline(lines, l);) out << "# " << l << "\n";
    } catch (const std::invalid_argument& e) {
      err << "tms-fire: " << e.what() << "\n";
      return exit_error;
    }
    return exit_ok;
  }

  // ---- set up -----------------------------------------------------------------------------------
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output folder " + dir.string() + ": " + ec.message());
  RunState st;
  tms::Checkpoint<State> cp;
  bool have_checkpoint = false;
  const std::string sig = signature(resolved);
  const auto checkpoint_path = dir / "checkpoint.bin";
  double R0 = sc.sample.particle_radius;
  tms::ParticleSet green;
  if (resuming) {
    std::string blob;
    cp = tms::read_checkpoint<State>(checkpoint_path, sig, &blob);
    st.deserialise(blob);
    have_checkpoint = true;
    green = cp.particles;
    if (sc.sample.source == "file") {
      double mean = 0;
      for (double r : green.radius) mean += r;
      R0 = mean / static_cast<double>(green.size()) / sc.sample.radius_scale;
    }
    if (!opt.quiet) err << "tms-fire: resuming " << dir.string() << " at t = " << cp.time << " s (step " << cp.steps << ")\n";
  } else {
    tms::write_file_atomic(dir / "scenario.resolved.toml", resolved);
    GreenBody gb = make_green_body(backend, sc);
    if (!opt.quiet) err << "tms-fire: " << gb.report;
    green = std::move(gb.particles);
    st.pores = gb.pores;
    R0 = gb.unscaled_radius;
  }
  d.particles = green.size();
  for (auto f : green.flags) d.outer += (f & tms::flag::outer) != 0;
  d.pores = st.pores.size();
  {
    const tms::Cylinder c = tms::bounding_cylinder(green, 0, 0);
    d.numerical_diameter = sc.sample.source == "generate" ? sc.sample.diameter : 2.0 * c.radius;
  }
  d.area_scaling = sc.scaling.area_scaling > 0 ? sc.scaling.area_scaling : d.numerical_diameter / sc.scaling.experimental_diameter;
  {
    const double ratio = d.numerical_diameter / sc.scaling.experimental_diameter;
    d.length_scaling = sc.scaling.length_scaling > 0 ? sc.scaling.length_scaling : ratio * ratio;
  }
  const auto heat = make_heat<Props>(sc, d.area_scaling, d.length_scaling);
  tms::SimulationConfig cfg;
  cfg.time_step = dt;
  cfg.density = sc.material.density;
  cfg.mass_scale = sc.scaling.mass_scale;
  cfg.skin = sc.time.skin;
  cfg.environment_temperature = furnace.temperature(have_checkpoint ? cp.time : 0.0);
  Sim sim = have_checkpoint ? Sim(backend, cp, law, heat, cfg) : Sim(backend, green, law, heat, cfg);
  sim.set_environment([furnace](double t) { return furnace.temperature(t); });

  // Time scales and stability (refuses an unstable step with the numbers).
  {
    const auto recs = sim.contacts();
    for (double r : green.radius) d.mean_radius += r;
    d.mean_radius /= static_cast<double>(green.size());
    for (const auto& c : recs)
      if (c.overlap > d.green_overlap) d.green_overlap = c.overlap;
    if (!(d.green_overlap > 0)) d.green_overlap = 1e-3 * d.mean_radius;
    d.green_overlap = std::min(d.green_overlap, 0.5 * d.mean_radius);
    d.thermal_limit = sim.max_stable_heat_step();
    d.time_scales = tms::time_scales(law, time_scale_input(sc, d, dt)).text;
  }
  if (!opt.quiet) {
    err << "tms-fire: " << d.particles << " particles, " << d.outer << " outer, S_a = " << detail::g(d.area_scaling)
        << ", S_l = " << detail::g(d.length_scaling) << ", " << d.total_steps << " steps of " << dt << " s on "
        << B::name;
    if constexpr (requires { backend.thread_count(); }) err << " (" << backend.thread_count() << " threads)";
    char mem[96];
    std::snprintf(mem, sizeof mem, ", %.4g MB on the backend (%.0f B per particle)\n", static_cast<double>(sim.memory_bytes()) / 1e6,
                  static_cast<double>(sim.memory_bytes()) / static_cast<double>(sim.size()));
    err << mem
        << d.time_scales;
  }

  if (!resuming) {
    const tms::ParticleSet p0 = sim.particles();
    const auto recs0 = sim.contacts();
    st.initial = tms::sample_dimensions(sim);  // as every series row measures it
    st.initial_density = tms::solid_volume(p0, recs0) / st.initial.volume;
  }

  // ---- schedule ---------------------------------------------------------------------------------
  const auto& o = sc.output;
  const std::size_t end_step = d.total_steps;
  const std::size_t series_every = std::max<std::size_t>(1, steps_for(o.series_interval, dt));
  const std::size_t vtu_every = o.vtu_interval > 0 ? std::max<std::size_t>(1, steps_for(o.vtu_interval, dt)) : 0;
  const std::size_t checkpoint_every = o.checkpoint_interval > 0 ? std::max<std::size_t>(1, steps_for(o.checkpoint_interval, dt)) : 0;
  const std::size_t csv_every = static_cast<std::size_t>(o.csv_interval);
  std::set<std::size_t> profile_steps;
  for (double t : o.profile_times)
    if (steps_for(t, dt) <= end_step) profile_steps.insert(steps_for(t, dt));
  profile_steps.insert(end_step);
  profile_steps.insert(0);

  const std::size_t bins = static_cast<std::size_t>(o.histogram_bins);
  const double section_half = 2.0 * R0;  // two particle layers: |y - y_axis| <= 2 R0

  // Snapshots, the CSV files and checkpoints are written in order on a second thread while the run steps
  // on (tms/io/background_writer.hpp); the run drains it before it reports its outputs consistent.
  tms::BackgroundWriter writer;
  auto record = [&](std::size_t step, bool series, bool profile, bool vtu, bool csv) {
    // a series row comes from backend reductions; the particles come to the host only for profiles
    // and snapshots, the contact list only for the outputs that need every contact
    const tms::ParticleSet p = vtu || csv ? sim.particles() : profile ? sim.particle_geometry() : tms::ParticleSet{};
    const auto recs = profile || vtu ? sim.contacts() : decltype(sim.contacts()){};
    const double t = sim.time();
    const Observation ob = observe(sim, st, t, furnace.temperature(t), R0);
    if (series) {
      st.series += series_row(ob);
      st.last_density = ob.density_bulk;
      st.last_time = t;
      for (std::size_t k = 0; k < st.pores.size(); ++k) {
        const auto& q = st.pores[k];
        const double empty = tms::nearest_surface_distance(sim, q.centre);
        const double solid = tms::local_solid_fraction(sim, q.centre, q.radius);
        st.defects += detail::g(t) + "," + std::to_string(k) + "," + detail::g(q.radius) + "," + detail::g(std::max(0.0, empty)) + "," +
                      detail::g((1.0 - solid) * tms::sphere_volume(q.radius)) + "," + detail::g(1.0 - solid) + "\n";
      }
    }
    if (profile) {
      const auto prof = tms::radial_profile(p, recs, ob.dims, static_cast<std::size_t>(o.probe_count));
      for (std::size_t k = 0; k < prof.size(); ++k) {
        const auto& q = prof[k];
        st.profiles += detail::g(t) + "," + std::to_string(k) + "," + detail::g(q.distance) + "," + detail::g(q.temperature) + "," +
                       detail::g(q.coordination) + "," + detail::g(q.neck_ratio) + "," + detail::g(q.solid_fraction) + "," +
                       std::to_string(q.particles) + "\n";
      }
      const auto h = tms::neck_histogram(p, recs, bins, 1.0);
      for (std::size_t b = 0; b < bins; ++b)
        st.histograms += detail::g(t) + "," + detail::g(double(b) / double(bins)) + "," + detail::g(double(b + 1) / double(bins)) + "," +
                         std::to_string(h[b]) + "\n";
      const auto neck = tms::particle_neck_ratios(p, recs);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const tms::Vec3 r = p.position[i] - ob.dims.centre;
        if (std::abs(r.y) > section_half || r.x < 0) continue;
        const double strain = 0.25 * neck[i] * neck[i];
        const double local = st.initial_density / std::pow(1.0 - std::min(strain, 0.99), 3);
        st.section += detail::g(t) + "," + detail::g(r.x) + "," + detail::g(r.z) + "," + detail::g(p.radius[i]) + "," +
                      detail::g(p.temperature[i]) + "," + detail::g(local) + "\n";
      }
    }
    if (vtu || csv) {
      char name[64];
      std::snprintf(name, sizeof name, "particles_%09zu", step);
      if (vtu) {
        tms::VtuFields f;
        const auto z = tms::coordination_numbers(p.size(), recs);
        f.coordination.assign(z.begin(), z.end());
        f.neck_ratio = tms::particle_neck_ratios(p, recs);
        writer.submit([path = dir / (std::string(name) + ".vtu"), p, f = std::move(f)] { tms::write_vtu(path, p, f); });
        st.snapshots.push_back({t, std::string(name) + ".vtu"});
      }
      if (csv) writer.submit([path = dir / (std::string(name) + ".csv"), p] { tms::io::write_particle_csv(path, p); });
    }
    return ob;
  };

  // The tables so far and the PVD index, after the snapshots queued before them.
  auto flush = [&]() {
    writer.submit([dir, series = st.series, profiles = st.profiles, histograms = st.histograms, section = st.section,
                   defects = st.pores.empty() ? std::string() : st.defects, pores = !st.pores.empty(), snapshots = st.snapshots] {
      tms::write_file_atomic(dir / "series.csv", std::string(series_header) + series);
      tms::write_file_atomic(dir / "profiles.csv",
                             "time_s,probe,distance,temperature_K,coordination,neck_ratio,relative_density,particles\n" + profiles);
      tms::write_file_atomic(dir / "neck_histogram.csv", "time_s,neck_ratio_low,neck_ratio_high,contacts\n" + histograms);
      tms::write_file_atomic(dir / "section.csv", "time_s,x_m,z_m,radius_m,temperature_K,relative_density_neck\n" + section);
      if (pores)
        tms::write_file_atomic(dir / "defects.csv",
                               "time_s,pore,radius_m,empty_sphere_radius_m,void_volume_m3,void_fraction\n" + defects);
      tms::write_pvd(dir / "particles.pvd", snapshots);
    });
  };
  auto save_checkpoint = [&]() {
    writer.submit([path = checkpoint_path, cp = sim.checkpoint(), sig, blob = st.serialise()] {
      tms::write_checkpoint(path, cp, sig, blob);
    });
  };

  // ---- run ----------------------------------------------------------------------------------------
  interrupt_requested.store(0);
  auto previous = std::signal(SIGINT, on_sigint);
  struct Restore {
    decltype(previous) h;
    ~Restore() { std::signal(SIGINT, h); }
  } restore{previous};

  Observation last{};  // the latest observation, for the progress line (also before the first series row)
  if (sim.step_count() == 0) {
    last = record(0, true, profile_steps.count(0) > 0, true, csv_every > 0);
    flush();
    writer.drain();  // a bad output folder fails here, before the first step
  } else {
    last = record(sim.step_count(), false, false, false, false);  // a resumed run: observed, nothing written
  }
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  const std::size_t first_step = sim.step_count();
  bool interrupted = false, wall_limit = false;
  double output_seconds = 0;  // wall time spent observing and writing (the rest is stepping)
  double observe_seconds = 0, checkpoint_seconds = 0;  // its parts: observables and snapshot data, checkpoint downloads
  while (sim.step_count() < end_step) {
    sim.step();
    const std::size_t s = sim.step_count();
    const bool at_end = s == end_step;
    const bool series = s % series_every == 0 || at_end;
    const bool profile = profile_steps.count(s) > 0;
    const bool vtu = (vtu_every && s % vtu_every == 0) || at_end;
    const bool csv = csv_every && (s % csv_every == 0 || at_end);
    const auto o0 = std::chrono::steady_clock::now();
    if (series || profile || vtu || csv) last = record(s, series, profile, vtu, csv);
    const auto o1 = std::chrono::steady_clock::now();
    observe_seconds += std::chrono::duration<double>(o1 - o0).count();
    wall_limit = opt.max_wall_time > 0 && std::chrono::duration<double>(o0 - wall0).count() >= opt.max_wall_time;
    const bool stop = interrupt_requested.load() != 0 || wall_limit ||
                      (opt.stop_after_steps && s - first_step >= opt.stop_after_steps);
    if ((checkpoint_every && s % checkpoint_every == 0) || vtu || at_end || stop) flush();
    if ((checkpoint_every && s % checkpoint_every == 0) || at_end || stop) {
      const auto c0 = std::chrono::steady_clock::now();
      save_checkpoint();
      checkpoint_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    }
    const auto now = std::chrono::steady_clock::now();
    output_seconds += std::chrono::duration<double>(now - o0).count();
    if (stop && !at_end) {
      interrupted = true;
      break;
    }
    if (!opt.quiet && std::chrono::duration<double>(now - last_progress).count() >= 2.0) {
      last_progress = now;
      const double wall = std::chrono::duration<double>(now - wall0).count();
      const double rate = static_cast<double>(s - first_step) / wall;
      char line[256];
      std::snprintf(line, sizeof line,
                    "t = %.1f / %.1f s  furnace %.0f K  %.0f steps/s  ETA %s  mean T %.0f K  density %.4f\n", sim.time(),
                    sc.total_time(), furnace.temperature(sim.time()), rate,
                    detail::duration_text(static_cast<double>(end_step - s) / rate).c_str(), last.mean, last.density_bulk);
      err << line << std::flush;
    }
  }
  double wait_seconds = 0;
  {  // every queued file complete before the run reports anything (time waited counts as outputs)
    const auto d0 = std::chrono::steady_clock::now();
    writer.drain();
    wait_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - d0).count();
    output_seconds += wait_seconds;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double steps_run = static_cast<double>(sim.step_count() - first_step);
  char timing[384];
  std::snprintf(timing, sizeof timing,
                "tms-fire: wall %.1f s: stepping %.1f s (%.3g ms per step, %.3g particle-steps/s), outputs %.1f s "
                "(observables and snapshot data %.1f s, checkpoint downloads %.1f s, waiting for the writer %.1f s)\n",
                wall, wall - output_seconds, steps_run > 0 ? 1e3 * (wall - output_seconds) / steps_run : 0.0,
                wall > output_seconds ? steps_run * static_cast<double>(sim.size()) / (wall - output_seconds) : 0.0,
                output_seconds, observe_seconds, checkpoint_seconds, wait_seconds);
  if (interrupted) {
    err << timing << "tms-fire: " << (wall_limit ? "stopped at the wall-time limit" : "interrupted") << " at t = " << sim.time()
        << " s (step " << sim.step_count() << "); outputs and checkpoint are consistent. Continue with: tms-fire --resume "
        << dir.string() << "\n";
    return wall_limit ? exit_wall_limit : exit_interrupted;
  }
  if (end_step == 0 || sim.step_count() == first_step) {  // nothing ran (resumed a finished run)
    flush();
    save_checkpoint();
    writer.drain();
  }

  // ---- summary and plots ------------------------------------------------------------------------
  const Observation fin = observe(sim, st, sim.time(), furnace.temperature(sim.time()), R0);
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "tms-fire: done, %zu particles, t = %.1f s in %.1f s wall (%.0f steps/s). Final: centre %.1f K, relative "
                "density %.4f (bulk) %.4f (local) %.4f (neck), coordination %.2f, r_c/R %.3f, radial shrinkage %.2f %%, "
                "axial %.2f %%\n",
                sim.size(), sim.time(), wall, wall > 0 ? static_cast<double>(sim.step_count() - first_step) / wall : 0.0,
                fin.centre, fin.density_bulk, fin.density_local, fin.density_neck, fin.coordination, fin.neck_ratio,
                100 * fin.radial, 100 * fin.axial);
  out << summary << timing;
  if (sc.output.plots) {
    const auto script = detail::find_plot_script();
    // the first Python with matplotlib (a pyenv python3 may lack the Debian package's module)
    std::string python;
    for (const char* py : {"python3", "/usr/bin/python3"})
      if (std::system((std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0) {
        python = py;
        break;
      }
    if (!script.empty() && !python.empty()) {
      const std::string cmd = python + " " + detail::shell_quote(script.string()) + " " + detail::shell_quote(dir.string()) +
                              (opt.quiet ? " >/dev/null 2>&1" : " 1>&2");
      if (std::system(cmd.c_str()) != 0) err << "tms-fire: the plots failed; make them later with: " << cmd << "\n";
    } else {
      err << "tms-fire: no plots (" << (python.empty() ? "python3 with matplotlib not found" : "scripts/plot_fire.py not found")
          << "); make them later with: python3 scripts/plot_fire.py " << dir.string() << "\n";
    }
  }
  out << "tms-fire: outputs in " << dir.string() << "\n";
  return exit_ok;
}

template <class B>
int run_backend(const B& backend, const Options& opt, const tms::Scenario& sc, const std::string& resolved) {
  if (sc.material.properties == "constant") return run_with<B, tms::ConstantProperties>(backend, opt, sc, resolved);
  return run_with<B, tms::AluminaProperties>(backend, opt, sc, resolved);
}

}  // namespace fire
