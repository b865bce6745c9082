// tms/io/scenario.hpp: a firing scenario (what tms-fire runs) as SI numbers: the struct with its
// defaults, the key list, the checks and the derived values. Host only, and free of toml++ so that a
// translation unit nvcc compiles (tms-fire's CUDA part) can take a Scenario; reading TOML, `--set`
// overrides and writing scenario.resolved.toml are in tms/io/scenario_toml.hpp.
//
// Defaults are MODEL.md's (the paper's 22 um cylinder of 1.16 million particles fired at 1350 °C).
// Every key is declared once, in visit_fields(): its section, name, unit, allowed range and doc line.
// Reading, --set, writing and the documentation table all walk that one list, so they cannot
// disagree. Errors are ScenarioError, whose message names the file, the key, the value and the range;
// an unknown key names the nearest valid one (edit distance). Every range is physical (limits below,
// docs/fast_firing.md says where each comes from); validate_scenario() (tms/io/scenario_checks.hpp,
// included at the end) checks the keys against each other.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "tms/io/scenario_wall.hpp"

namespace tms {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Scenario {
  struct Sample {
    std::string source = "generate";  // "generate" (force-biased packing) or "file" (particle CSV)
    std::string file;                 // particle CSV (source = "file"), relative to the scenario file
    double diameter = 22e-6;          // cylinder diameter [m] (MODEL.md 6)
    double height = 22e-6;            // cylinder height [m]
    double particle_radius = 1e-7;    // R0, radius before the scaling [m]
    double radius_scale = 1.015;      // every radius times this after packing
    double packing_fraction = 0.62;   // target solid fraction of the packing
    double relax_overlap = 0.0;       // packing stops below this largest overlap / diameter (0: generator default)
    std::int64_t seed = 1;            // packing seed
    std::string outer_layer = "paper";  // "paper" (N_outer = A/(pi R0^2)) or "shell" (one diameter)
    std::int64_t defect_count = 0;    // artificial pores (mesopores)
    double defect_radius_min = 1e-6;  // pore radius range [m]
    double defect_radius_max = 1e-6;
    std::int64_t defect_seed = 7;
  } sample;
  struct Material {
    double density = 3950.0;          // rho [kg/m^3]
    double youngs_modulus = 3.8e11;   // E [Pa]
    double poisson_ratio = 0.23;      // nu
    std::string properties = "alumina";  // "alumina" (eqs. 1, 2) or "constant"
    double heat_capacity = 767.0;     // c_p for properties = "constant" [J/(kg K)]
    double conductivity = 32.9;       // kappa for properties = "constant" [W/(m K)]
  } material;
  // A second powder mixed into the green body (tms::Materials<2>): its share of the solid volume, its
  // particle radius and its constants. 0: one powder. Thermal properties: with [material] properties =
  // "alumina" both powders follow the alumina correlations; with "constant" each has its own c_p, kappa.
  // Mixed pairs take the mixed E* and G* (A.10, A.11); the sintering constants are [sintering]'s.
  struct Powder2 {
    double volume_fraction = 0.0;     // share of the solid volume [-]
    double particle_radius = 2e-7;    // R0 of the second powder before the radius scaling [m]
    double density = 3950.0;          // rho [kg/m^3]
    double youngs_modulus = 3.8e11;   // E [Pa]
    double poisson_ratio = 0.23;      // nu
    double heat_capacity = 767.0;     // c_p when [material] properties = "constant" [J/(kg K)]
    double conductivity = 32.9;       // kappa when [material] properties = "constant" [W/(m K)]
  } powder2;
  struct Contact {
    double restitution = 0.1;         // e
    double friction = 0.5;            // mu (< 0: no Coulomb limit)
  } contact;
  struct Sintering {
    double minimum_temperature = 1373.15;  // T_min [K]
    double max_neck_ratio = 0.8;           // stop criterion r_c/R -> delta_max
    double alpha = 4.5, beta = 4.0;
    double surface_energy = 1.1;           // gamma_s [J/m^2]
    double slip_viscosity = 0.01;          // eta
    double atomic_volume = 8.47e-30;       // Omega [m^3]
    double boundary_diffusivity = 1.3e-8;  // delta_b D_0b [m^3/s]
    double activation_energy = 4.75e5;     // Q_b [J/mol]
  } sintering;
  struct HeatSection {
    double emissivity = 0.8;
    double stefan_boltzmann = 5.670374419e-8;
    double convection_coefficient = 5.0;   // h_c [W/(m^2 K)]
    double resistivity_minimum = 0.18;     // f*
    double lambda_min = 0.03, lambda_max = 0.05;
    double normalising_length_factor = 1.0;  // L = factor * R (1: paper, 2: MUSEN)
  } heat;
  struct Scaling {
    double mass_scale = 1.8e19;             // S_m; 0: "auto", chosen from the body's inertia (fire_plan.hpp)
    double experimental_diameter = 0.02;    // d_exp [m]
    double area_scaling = 0.0;              // S_a (0: d_num / d_exp)
    double length_scaling = 0.0;            // S_l (0: (d_num / d_exp)^2)
  } scaling;
  struct Furnace {
    double initial_temperature = 298.15;    // T_0, furnace and particles at t = 0 [K]
    double hold_temperature = 1623.15;      // T_hold [K]
    double heating_rate = 0.0;              // [K/s]; 0: instantaneous
    double hold_time = 1200.0;              // [s] after reaching T_hold
  } furnace;
  struct Time {
    double time_step = 1e-3;                // dt [s]; 0: "auto", chosen from the time scales (fire_plan.hpp)
    double end_time = 0.0;                  // [s]; 0: ramp + hold_time
    double skin = 0.0;                      // Verlet skin [m]; 0: automatic
  } time;
  struct Output {
    double series_interval = 1.0;           // series.csv row every [s] of furnace time
    std::vector<double> profile_times{60, 120, 240, 350, 540, 1200};  // profiles.csv at these times [s] (and the end)
    double vtu_interval = 30.0;             // .vtu snapshot every [s]; 0: start and end only
    std::int64_t csv_interval = 0;          // particle CSV every N steps; 0: none
    double checkpoint_interval = 60.0;      // checkpoint every [s] of furnace time; 0: only at the end
    std::int64_t probe_count = 9;           // probe spheres along the diameter
    std::int64_t histogram_bins = 20;       // neck-size histogram bins over r_c/R in [0, 1]
    bool plots = true;                      // run scripts/plot_fire.py at the end if python3 + matplotlib exist
  } output;
  // Walls, substrates and punches: [[walls]] tables, one per wall (keys: tms/io/scenario_walls.hpp).
  std::vector<ScenarioWall> walls;

  // Derived values.
  double ramp_time() const {
    return furnace.heating_rate > 0 ? std::max(0.0, furnace.hold_temperature - furnace.initial_temperature) / furnace.heating_rate : 0.0;
  }
  double total_time() const { return time.end_time > 0 ? time.end_time : ramp_time() + furnace.hold_time; }
  // The thermal similarity factors (MODEL.md 5) for a numerical sample of diameter d_num: the given
  // S_a and S_l, or d_num / d_exp and (d_num / d_exp)^2. The one place they are derived (a read
  // sample's d_num is that of its bounding cylinder, known only once the particles are read).
  struct ThermalScaling {
    double area = 0, length = 0;  // S_a, S_l
  };
  ThermalScaling thermal_scaling(double numerical_diameter) const {
    const double ratio = numerical_diameter / scaling.experimental_diameter;
    return {scaling.area_scaling > 0 ? scaling.area_scaling : ratio, scaling.length_scaling > 0 ? scaling.length_scaling : ratio * ratio};
  }
  double area_scaling() const { return thermal_scaling(sample.diameter).area; }
  double length_scaling() const { return thermal_scaling(sample.diameter).length; }
};

// Physical limits the bounds below come from.
namespace limits {
// The alumina correlations (1) and (2) are fits to Munro's evaluated data for sintered alpha-alumina
// (paper ref. [57]; J. Am. Ceram. Soc. 80 (1997) 1919), tabulated from 20 °C to 1500 °C. Outside
// that range they extrapolate (c_p turns negative below about 110 K).
inline constexpr double alumina_min_temperature = 293.15;   // [K] 20 °C
inline constexpr double alumina_max_temperature = 1773.15;  // [K] 1500 °C
// Solid-state sintering ends where the solid melts: Al2O3 at 2050 °C (Munro 1997).
inline constexpr double melting_temperature = 2323.15;      // [K]
// Particles in one run: 5e7 at about 0.85 kB each (docs/fast_firing.md) is about 42 GB, what an 80 GB
// GPU holds beside its neighbour list; the host needs about as much.
inline constexpr double max_particles = 5e7;
// Steps in one run.
inline constexpr double max_steps = 1e10;
}  // namespace limits

namespace detail {

using ScenarioRef = std::variant<double*, std::int64_t*, bool*, std::string*, std::vector<double>*>;

struct ScenarioField {
  const char* section;
  const char* key;
  ScenarioRef ref;
  const char* unit;
  double min = -HUGE_VAL, max = HUGE_VAL;  // numbers (vector elements too)
  bool min_open = false, max_open = false;  // exclusive bounds
  const char* choices = nullptr;           // strings: "a|b"
  const char* doc = "";
  const char* word = nullptr;              // numbers: a word that may stand for the number, kept as 0 ("auto")
};

inline std::string format_number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float, not integer
  return s;
}

inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

inline std::string range_text(const ScenarioField& f) {
  if (f.choices) {
    std::string c = f.choices, out;
    std::size_t p = 0;
    while (true) {
      const std::size_t q = c.find('|', p);
      out += "\"" + c.substr(p, q == std::string::npos ? std::string::npos : q - p) + "\"";
      if (q == std::string::npos) break;
      out += " or ";
      p = q + 1;
    }
    return "one of " + out;
  }
  if (std::holds_alternative<bool*>(f.ref)) return "true or false";
  if (std::holds_alternative<std::string*>(f.ref)) return "a string";
  std::string out;
  const bool lo = std::isfinite(f.min), hi = std::isfinite(f.max);
  const bool integer = std::holds_alternative<std::int64_t*>(f.ref);
  auto format_bound = [&](double v) {
    if (!integer) return format_number(v);
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", v);
    return std::string(b);
  };
  if (lo && hi)
    out = std::string(f.min_open ? "(" : "[") + format_bound(f.min) + ", " + format_bound(f.max) + (f.max_open ? ")" : "]");
  else if (lo)
    out = std::string(f.min_open ? "> " : ">= ") + format_bound(f.min);
  else if (hi)
    out = std::string(f.max_open ? "< " : "<= ") + format_bound(f.max);
  else
    out = "any finite number";
  if (std::holds_alternative<std::vector<double>*>(f.ref)) out = "a list of numbers, each " + out;
  if (std::holds_alternative<std::int64_t*>(f.ref)) out = "an integer " + out;
  if (*f.unit) out += std::string(" ") + f.unit;
  if (f.word) out += std::string(", or \"") + f.word + "\"";
  return out;
}

}  // namespace detail

// Calls f(const detail::ScenarioField&) for every key, in file order.
template <class F>
void visit_fields(Scenario& s, F&& f) {
  using detail::ScenarioField;
  const double inf = HUGE_VAL;
  auto num = [&](const char* sec, const char* key, auto* ref, const char* unit, double lo, double hi, bool lo_open,
                 bool hi_open, const char* doc) {
    ScenarioField x{sec, key, ref, unit, lo, hi, lo_open, hi_open, nullptr, doc};
    f(static_cast<const ScenarioField&>(x));
  };
  auto str = [&](const char* sec, const char* key, std::string* ref, const char* choices, const char* doc) {
    ScenarioField x{sec, key, ref, "", -inf, inf, false, false, choices, doc};
    f(static_cast<const ScenarioField&>(x));
  };
  auto& a = s.sample;
  str("sample", "source", &a.source, "generate|file", "generate a force-biased packing, or read a particle CSV");
  str("sample", "file", &a.file, nullptr, "particle CSV (x,y,z,radius[,...]) when source = \"file\"; relative to the scenario file");
  num("sample", "diameter", &a.diameter, "m", 0, 1, true, false, "cylinder diameter d_num");
  num("sample", "height", &a.height, "m", 0, 1, true, false, "cylinder height");
  num("sample", "particle_radius", &a.particle_radius, "m", 1e-9, 1e-3, false, false, "particle radius R0 before the radius scaling (powders: 1 nm to 1 mm)");
  num("sample", "radius_scale", &a.radius_scale, "", 1, 1.2, false, false, "every radius times this after packing (initial connectivity)");
  num("sample", "packing_fraction", &a.packing_fraction, "", 0.05, 0.74, false, false, "target solid fraction of the packing");
  num("sample", "relax_overlap", &a.relax_overlap, "", 0, 0.1, false, false, "packing relaxes until the largest overlap / diameter is below this (0: generator default)");
  num("sample", "seed", &a.seed, "", 0, 9.2e18, false, false, "packing seed");
  str("sample", "outer_layer", &a.outer_layer, "paper|shell", "outer-layer rule: paper (N_outer = A/(pi R0^2)) or shell (centres within one diameter of the surface)");
  num("sample", "defect_count", &a.defect_count, "", 0, 1e6, false, false, "number of artificial pores");
  num("sample", "defect_radius_min", &a.defect_radius_min, "m", 0, 1, true, false, "smallest pore radius");
  num("sample", "defect_radius_max", &a.defect_radius_max, "m", 0, 1, true, false, "largest pore radius");
  num("sample", "defect_seed", &a.defect_seed, "", 0, 9.2e18, false, false, "seed of the pore positions");
  auto& m = s.material;
  num("material", "density", &m.density, "kg/m^3", 100, 30000, false, false, "true density rho (thermal mass; solids: osmium, the densest, 22,590)");
  num("material", "youngs_modulus", &m.youngs_modulus, "Pa", 1e6, 1.2e12, false, false, "Young's modulus E (solids: soft rubber to diamond)");
  num("material", "poisson_ratio", &m.poisson_ratio, "", -1, 0.5, true, true, "Poisson's ratio nu");
  str("material", "properties", &m.properties, "alumina|constant", "c_p(T), kappa(T): alumina correlations (1, 2) or constants");
  num("material", "heat_capacity", &m.heat_capacity, "J/(kg K)", 10, 1e4, false, false, "c_p when properties = \"constant\"");
  num("material", "conductivity", &m.conductivity, "W/(m K)", 1e-3, 3000, false, false, "kappa when properties = \"constant\" (solids: aerogel to diamond)");
  auto& q = s.powder2;
  num("powder2", "volume_fraction", &q.volume_fraction, "", 0, 0.9, false, false, "share of the solid volume made of a second powder (0: one powder)");
  num("powder2", "particle_radius", &q.particle_radius, "m", 1e-9, 1e-3, false, false, "its particle radius R0 before the radius scaling");
  num("powder2", "density", &q.density, "kg/m^3", 100, 30000, false, false, "its true density");
  num("powder2", "youngs_modulus", &q.youngs_modulus, "Pa", 1e6, 1.2e12, false, false, "its Young's modulus (mixed pairs: E* of A.10)");
  num("powder2", "poisson_ratio", &q.poisson_ratio, "", -1, 0.5, true, true, "its Poisson's ratio");
  num("powder2", "heat_capacity", &q.heat_capacity, "J/(kg K)", 10, 1e4, false, false, "its c_p when [material] properties = \"constant\"");
  num("powder2", "conductivity", &q.conductivity, "W/(m K)", 1e-3, 3000, false, false, "its kappa when [material] properties = \"constant\"");
  auto& c = s.contact;
  num("contact", "restitution", &c.restitution, "", 0, 1, true, false, "coefficient of restitution e (Hertz-Mindlin)");
  num("contact", "friction", &c.friction, "", -1, 10, false, false, "Coulomb friction mu (< 0: no limit)");
  auto& g = s.sintering;
  num("sintering", "minimum_temperature", &g.minimum_temperature, "K", 0, limits::melting_temperature, true, false, "T_min: sintering from this contact temperature on (eq. 12)");
  num("sintering", "max_neck_ratio", &g.max_neck_ratio, "", 0, 1, true, false, "stop criterion r_c/R, gives delta_max (a neck is at most as wide as the particle)");
  num("sintering", "alpha", &g.alpha, "", 0, 100, true, false, "alpha (eq. 21; a geometric factor of order 1)");
  num("sintering", "beta", &g.beta, "", 0, 100, true, false, "beta (eq. 21; a geometric factor of order 1)");
  num("sintering", "surface_energy", &g.surface_energy, "J/m^2", 0, 10, false, false, "gamma_s (solids: 0.1 to 5)");
  num("sintering", "slip_viscosity", &g.slip_viscosity, "", 0, 100, false, false, "eta (eq. 22)");
  num("sintering", "atomic_volume", &g.atomic_volume, "m^3", 1e-31, 1e-27, false, false, "Omega (eq. 19)");
  num("sintering", "boundary_diffusivity", &g.boundary_diffusivity, "m^3/s", 0, 1e-3, true, false, "delta_b D_0b (eq. 19)");
  num("sintering", "activation_energy", &g.activation_energy, "J/mol", 0, 2e6, false, false, "Q_b (eq. 19)");
  auto& h = s.heat;
  num("heat", "emissivity", &h.emissivity, "", 0, 1, false, false, "eps (eq. 3)");
  num("heat", "stefan_boltzmann", &h.stefan_boltzmann, "W/(m^2 K^4)", 0, 1e-4, false, false, "sigma (SI; the 2022 MUSEN bug is 1000x)");
  num("heat", "convection_coefficient", &h.convection_coefficient, "W/(m^2 K)", 0, 1e4, false, false, "h_c (eq. 5)");
  num("heat", "resistivity_minimum", &h.resistivity_minimum, "", 0, 1, true, false, "f* of green necks (eq. 8)");
  num("heat", "lambda_min", &h.lambda_min, "", 0, 1, false, false, "delta/L below which f_res = f*");
  num("heat", "lambda_max", &h.lambda_max, "", 0, 1, false, false, "delta/L above which f_res = 1");
  num("heat", "normalising_length_factor", &h.normalising_length_factor, "", 0, 10, true, false, "L = factor * R (1: paper, 2: MUSEN)");
  auto& k = s.scaling;
  {
    ScenarioField x{"scaling", "mass_scale", &k.mass_scale, "", 1, 1e25, false, false, nullptr,
                    "S_m, mechanical mass scaling, or \"auto\": from the body's inertia (docs/fast_firing.md, \"The mass scaling\")",
                    "auto"};
    f(static_cast<const ScenarioField&>(x));
  }
  num("scaling", "experimental_diameter", &k.experimental_diameter, "m", 0, 10, true, false, "d_exp, the experimental sample the numerical one stands for");
  num("scaling", "area_scaling", &k.area_scaling, "", 0, 1, false, false, "S_a (0: d_num / d_exp)");
  num("scaling", "length_scaling", &k.length_scaling, "", 0, 1, false, false, "S_l (0: (d_num / d_exp)^2)");
  auto& u = s.furnace;
  num("furnace", "initial_temperature", &u.initial_temperature, "K", 0, limits::melting_temperature, true, false, "T_0 of furnace and particles (alumina: 293.15 to 1773.15)");
  num("furnace", "hold_temperature", &u.hold_temperature, "K", 0, limits::melting_temperature, true, false, "T_hold (alumina: 293.15 to 1773.15)");
  num("furnace", "heating_rate", &u.heating_rate, "K/s", 0, 1e5, false, false, "heating rate (0: instantaneous)");
  num("furnace", "hold_time", &u.hold_time, "s", 0, 1e9, false, false, "time at T_hold");
  auto& t = s.time;
  {
    ScenarioField x{"time", "time_step", &t.time_step, "s", 0, 1, true, false, nullptr,
                    "dt, or \"auto\": from the time scales (a fraction of the elastic limit, the sintering rate, the ramp; "
                    "docs/fast_firing.md)", "auto"};
    f(static_cast<const ScenarioField&>(x));
  }
  num("time", "end_time", &t.end_time, "s", 0, 1e9, false, false, "simulated furnace time (0: ramp + hold_time)");
  num("time", "skin", &t.skin, "m", 0, 1e-3, false, false, "Verlet skin, below R0 (0: a quarter of the largest radius)");
  auto& o = s.output;
  num("output", "series_interval", &o.series_interval, "s", 0, 1e9, true, false, "series.csv row interval");
  num("output", "profile_times", &o.profile_times, "s", 0, 1e9, false, false, "profiles.csv times (0 and the end are always added; times after the end are skipped)");
  num("output", "vtu_interval", &o.vtu_interval, "s", 0, 1e9, false, false, "ParaView snapshot interval (0: start and end)");
  num("output", "csv_interval", &o.csv_interval, "steps", 0, 9.2e18, false, false, "particle CSV snapshot every N steps (0: none)");
  num("output", "checkpoint_interval", &o.checkpoint_interval, "s", 0, 1e9, false, false, "checkpoint interval (0: at the end only)");
  num("output", "probe_count", &o.probe_count, "", 1, 1000, false, false, "probe spheres along the mid-height diameter");
  num("output", "histogram_bins", &o.histogram_bins, "", 1, 10000, false, false, "bins of the neck-size histogram over r_c/R in [0, 1]");
  ScenarioField plots{"output", "plots", &o.plots, "", -inf, inf, false, false, nullptr, "make PNG plots at the end (python3 + matplotlib)"};
  f(static_cast<const ScenarioField&>(plots));
}

inline std::vector<std::string> scenario_sections() {
  return {"sample", "material", "powder2", "contact", "sintering", "heat", "scaling", "furnace", "time", "output"};
}

namespace detail {

[[noreturn]] inline void scenario_fail(const std::string& where, const std::string& what) {
  throw ScenarioError(where + ": " + what);
}

inline std::string nearest_key(Scenario& s, std::string_view section, std::string_view key) {
  const std::string full = std::string(section) + "." + std::string(key);
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  visit_fields(s, [&](const ScenarioField& f) {
    const std::string cand = std::string(f.section) + "." + f.key;
    std::size_t d = edit_distance(full, cand);
    if (section == f.section) d = std::min(d, edit_distance(key, f.key));
    if (d < best_d) best_d = d, best = cand;
  });
  return best;
}

// A key as messages name it: "[section] key", or the bare key of a [[walls]] table (its location already
// says "([[walls]] N)").
inline std::string field_label(const ScenarioField& f) {
  if (std::string_view(f.section) == "walls") return f.key;
  return std::string("[") + f.section + "] " + f.key;
}

// Checks a number against the field's range; `where` names the file or --set.
inline void check_range(const std::string& where, const ScenarioField& f, double v, const std::string& shown) {
  const bool ok = std::isfinite(v) && (f.min_open ? v > f.min : v >= f.min) && (f.max_open ? v < f.max : v <= f.max);
  if (!ok)
    scenario_fail(where, field_label(f) + " = " + shown + " is out of range; allowed: " +
                             range_text(f));
}

}  // namespace detail

namespace detail {
// A field's current value as text (TOML syntax for numbers, booleans and arrays); `quote` writes a string.
template <class Quote>
std::string format_value(const ScenarioField& f, Quote quote) {
  std::string value;
  std::visit(
      [&](auto* ref) {
        using T = std::remove_pointer_t<decltype(ref)>;
        if constexpr (std::is_same_v<T, double>) value = f.word && *ref == 0.0 ? quote(f.word) : format_number(*ref);
        else if constexpr (std::is_same_v<T, std::int64_t>) value = std::to_string(*ref);
        else if constexpr (std::is_same_v<T, bool>) value = *ref ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) value = quote(*ref);
        else {
          value = "[";
          for (std::size_t i = 0; i < ref->size(); ++i) value += (i ? ", " : "") + format_number((*ref)[i]);
          value += "]";
        }
      },
      f.ref);
  return value;
}
}  // namespace detail

namespace detail {
inline std::string wall_reference_rows();  // tms/io/scenario_walls.hpp
}  // namespace detail

// A Markdown table of every key: section, key, default, unit, allowed, meaning (docs/fast_firing.md).
inline std::string scenario_reference_table() {
  Scenario s;
  std::ostringstream out;
  out << "| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
  visit_fields(s, [&](const detail::ScenarioField& f) {
    const std::string value = detail::format_value(f, [](const std::string& v) { return "\"" + v + "\""; });
    std::string range = detail::range_text(f);
    out << "| `" << f.section << "." << f.key << "` | `" << value << "` | " << f.unit << " | " << range << " | " << f.doc
        << " |\n";
  });
  out << detail::wall_reference_rows();  // each [[walls]] table's keys
  return out.str();
}

}  // namespace tms

#include "tms/io/scenario_checks.hpp"  // validate_scenario(): the checks across keys
#include "tms/io/scenario_walls.hpp"   // the [[walls]] keys and their checks
