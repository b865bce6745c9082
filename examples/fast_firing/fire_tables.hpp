// fire_tables.hpp: tms-fire's CSV tables, each defined once: its file, its columns (with what a
// non-finite value there most likely means) and the function that formats its rows beside them. A row
// is complete and finite or not written: a non-finite value throws NonFiniteValue, which names the
// table, the column and the likely cause (the run loop adds the step), so no NaN leaves the program.
// Also the series observation (one row, reduced on the backend) and the check of a particle state
// before it goes into a snapshot or a checkpoint.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <tms/analysis/contact_sums.hpp>
#include <tms/analysis/density.hpp>
#include <tms/analysis/musen_density.hpp>
#include <tms/analysis/necks.hpp>
#include <tms/analysis/particle_sums.hpp>
#include <tms/analysis/profiles.hpp>
#include <tms/analysis/shrinkage.hpp>
#include <tms/contact/regime.hpp>
#include <tms/core/particles.hpp>
#include <tms/sample/defects.hpp>

namespace fire {

namespace detail {
inline std::string fixed(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}
inline std::string g(double v) { return fixed("%.10g", v); }
}  // namespace detail

// A value that is not finite where a file needs a number.
struct NonFiniteValue : std::runtime_error {
  NonFiniteValue(const std::string& what_, std::string where_, std::string cause_)
      : std::runtime_error(what_), where(std::move(where_)), cause(std::move(cause_)) {}
  std::string where;  // e.g. "series.csv column relative_density_bulk"
  std::string cause;  // the likely cause, as advice
};

// Likely causes, by what a column measures.
namespace cause {
inline constexpr const char* heat =
    "the temperatures went unstable: the time step is too large for the heat equation (see the thermal limit in the report "
    "at the start; lower [time] time_step)";
inline constexpr const char* size =
    "the sample's size is not finite: a particle far from the others, or positions that went unstable (a time step too "
    "large for the contact stiffness: see the elastic step limit in the report at the start)";
inline constexpr const char* clock = "the clock or the furnace program is not finite (their keys are checked: please report it)";
inline constexpr const char* contacts = "the contact geometry is not finite: positions or radii went unstable (lower [time] time_step)";
inline constexpr const char* motion =
    "the velocities went unstable: the time step is too large for the contact stiffness (see the elastic step limit in the "
    "report at the start; lower [time] time_step or raise [scaling] mass_scale)";
}  // namespace cause

struct Column {
  std::string name;
  const char* cause;  // the likely cause when this column is not finite (nullptr: integer column)
};

// One CSV table: its file, its columns and its rows so far.
class Table {
 public:
  Table(const char* file, std::vector<Column> columns) : file_(file), columns_(std::move(columns)) {}

  const char* file() const { return file_; }
  std::string header() const {
    std::string h;
    for (const Column& c : columns_) h += (h.empty() ? "" : ",") + std::string(c.name);
    return h + "\n";
  }
  std::string text() const { return header() + rows_; }
  std::string& rows() { return rows_; }
  const std::string& rows() const { return rows_; }

  // One row, formatted (doubles "%.10g", integers exactly) and checked: throws NonFiniteValue.
  template <class... V>
  std::string row(const V&... values) const {
    return row_with({}, values...);
  }
  // The same with more columns after them (a run's walls).
  template <class... V>
  std::string row_with(const std::vector<double>& more, const V&... values) const {
    if (sizeof...(V) + more.size() != columns_.size()) throw std::logic_error(std::string(file_) + ": a row of the wrong width");
    std::string out;
    std::size_t k = 0;
    (append(out, columns_[k++], values), ...);
    for (double v : more) append(out, columns_[k++], v);
    out.back() = '\n';
    return out;
  }

 private:
  template <class V>
  void append(std::string& out, const Column& c, const V& v) const {
    if constexpr (std::is_integral_v<V>) {
      out += std::to_string(v);
    } else {
      if (!std::isfinite(v))
        throw NonFiniteValue(std::string(file_) + " column " + c.name + " = " + detail::g(v),
                             std::string(file_) + " column " + c.name, c.cause ? c.cause : "");
      out += detail::g(v);
    }
    out += ',';
  }

  const char* file_;
  std::vector<Column> columns_;
  std::string rows_;
};

// ---- series.csv: one row every series_interval, from backend reductions --------------------------

struct Observation {
  double time = 0, furnace = 0, centre = 0, surface = 0, mean = 0;
  double density_bulk = 0, density_local = 0, density_neck = 0, rate = 0;
  double density_musen = 0;  // MUSEN's definition, in the probe of density_local (docs/density.md)
  double coordination = 0, neck_ratio = 0, radial = 0, axial = 0;
  tms::RegimeCounts regimes;
  double kinetic = 0;
  tms::SampleDimensions dims;
  // With walls: the end layers' diameters and radial shrinkage, then per wall force_z, load,
  // pressure, travel and heat flow (series.csv's wall columns, in their order).
  std::vector<double> walls;
};

// The wall columns of series.csv (a run with walls): the bottom and top layers, then each wall's.
inline std::vector<Column> wall_columns(std::size_t walls) {
  using namespace cause;
  std::vector<Column> c{{"bottom_diameter_m", size}, {"top_diameter_m", size}, {"bottom_radial_shrinkage", size},
                        {"top_radial_shrinkage", size}};
  const char* force = "a wall's force is not finite: the contacts with it went unstable (lower [time] time_step, or a punch's "
                      "approach_speed: docs/walls.md)";
  for (std::size_t w = 1; w <= walls; ++w) {
    const std::string p = "wall" + std::to_string(w) + "_";
    for (const char* q : {"force_z_N", "load_N", "pressure_Pa", "travel_m"}) c.push_back({p + q, force});
    c.push_back({p + "heat_flow_W", heat});
  }
  return c;
}

inline Table series_table(std::size_t walls = 0) {
  using namespace cause;
  std::vector<Column> columns{{"time_s", clock}, {"furnace_K", clock}, {"centre_K", heat}, {"surface_K", heat}, {"mean_K", heat},
                              {"relative_density_bulk", size}, {"relative_density_local", size}, {"relative_density_neck", contacts},
                              {"densification_rate_per_s", size}, {"coordination", contacts}, {"neck_ratio", contacts},
                              {"radial_shrinkage", size}, {"axial_shrinkage", size}, {"contacts_elastic", nullptr},
                              {"contacts_sintering", nullptr}, {"contacts_repulsion", nullptr}, {"kinetic_energy_J", motion},
                              {"diameter_m", size}, {"height_m", size}, {"relative_density_musen", size}};
  if (walls > 0)
    for (Column& c : wall_columns(walls)) columns.push_back(std::move(c));
  return Table("series.csv", std::move(columns));
}

inline std::string series_row(const Table& t, const Observation& o) {
  return t.row_with(o.walls, o.time, o.furnace, o.centre, o.surface, o.mean, o.density_bulk, o.density_local, o.density_neck, o.rate,
               o.coordination, o.neck_ratio, o.radial, o.axial, o.regimes.elastic, o.regimes.sintering,
               o.regimes.sintering_repulsion, o.kinetic, o.dims.diameter, o.dims.height, o.density_musen);
}

// What a series row needs from the run besides the simulation.
struct SeriesReference {
  tms::SampleDimensions initial;
  tms::LayerDiameters initial_layers;  // with walls: the end layers' diameters at the start
  double initial_density = 0;  // rho_0: solid volume / V_0
  double last_density = 0, last_time = -1;
};

// The end layers of a run with walls: the centres within two particle diameters of the lowest and the
// highest (the layers a substrate or a punch touches, and the next).
inline double layer_thickness(double R0) { return 4.0 * R0; }

// One series row, reduced on the simulation's backend (contact_sums.hpp, particle_sums.hpp): a row at a
// million particles downloads neither the particles nor the contact list, only scalars.
template <class Sim>
Observation observe(const Sim& sim, const SeriesReference& ref, double time, double furnace, double R0) {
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
  o.density_bulk = tms::bulk_relative_density(ref.initial_density, ref.initial.volume, o.dims.volume);
  o.density_neck = tms::neck_relative_density(ref.initial_density, ns.mean_neck_ratio_squared);
  o.density_local = tms::local_solid_fraction(sim, o.dims.centre, 0.25 * o.dims.diameter);
  o.density_musen = tms::musen_solid_fraction(sim, o.dims.centre, 0.25 * o.dims.diameter);
  o.rate = ref.last_time >= 0 && time > ref.last_time ? (o.density_bulk - ref.last_density) / (time - ref.last_time) : 0.0;
  o.radial = tms::radial_shrinkage(ref.initial, o.dims);
  o.axial = tms::axial_shrinkage(ref.initial, o.dims);
  o.regimes = cs.regimes;
  if constexpr (Sim::has_walls) {
    const tms::LayerDiameters L = tms::end_layer_diameters(sim, layer_thickness(R0));
    const tms::LayerDiameters& L0 = ref.initial_layers;
    o.walls = {L.bottom, L.top, L0.bottom > 0 ? tms::shrinkage(L0.bottom, L.bottom) : 0.0,
               L0.top > 0 ? tms::shrinkage(L0.top, L.top) : 0.0};
    for (const auto& r : sim.walls().reports())
      o.walls.insert(o.walls.end(), {r.force.z, r.load, r.pressure, r.travel, r.heat_flow});
  }
  return o;
}

// ---- profiles.csv, neck_histogram.csv, section.csv: at the profile times ------------------------

inline Table profile_table() {
  using namespace cause;
  return Table("profiles.csv", {{"time_s", clock}, {"probe", nullptr}, {"distance", size}, {"temperature_K", heat},
                                {"coordination", contacts}, {"neck_ratio", contacts}, {"relative_density", size},
                                {"particles", nullptr}});
}

// A probe that holds no solid has no temperature (profiles.hpp gives NaN): its row is left out, so
// profiles.csv has up to probe_count rows per time (docs/fast_firing.md).
inline std::string profile_rows(const Table& t, double time, const std::vector<tms::ProfilePoint>& profile) {
  std::string rows;
  for (std::size_t k = 0; k < profile.size(); ++k) {
    const auto& q = profile[k];
    if (q.particles == 0 && std::isnan(q.temperature)) continue;
    rows += t.row(time, k, q.distance, q.temperature, q.coordination, q.neck_ratio, q.solid_fraction, q.particles);
  }
  return rows;
}

inline Table histogram_table() {
  return Table("neck_histogram.csv", {{"time_s", cause::clock}, {"neck_ratio_low", cause::contacts},
                                      {"neck_ratio_high", cause::contacts}, {"contacts", nullptr}});
}

template <class Counts>
std::string histogram_rows(const Table& t, double time, const Counts& counts) {
  std::string rows;
  const double bins = static_cast<double>(counts.size());
  for (std::size_t b = 0; b < counts.size(); ++b) rows += t.row(time, double(b) / bins, double(b + 1) / bins, counts[b]);
  return rows;
}

inline Table section_table() {
  using namespace cause;
  return Table("section.csv", {{"time_s", clock}, {"x_m", size}, {"z_m", size}, {"radius_m", size}, {"temperature_K", heat},
                               {"relative_density_neck", contacts}});
}

// The half-section two particle layers thick (|y - y_axis| <= half_width, x >= 0), each particle with
// its neck-based local density rho_0 / (1 - r_c^2/(4 R^2))^3.
inline std::string section_rows(const Table& t, double time, const tms::ParticleSet& p, const std::vector<double>& neck,
                                const tms::Vec3& centre, double half_width, double initial_density) {
  std::string rows;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const tms::Vec3 r = p.position[i] - centre;
    if (std::abs(r.y) > half_width || r.x < 0) continue;
    const double strain = 0.25 * neck[i] * neck[i];
    const double local = initial_density / std::pow(1.0 - std::min(strain, 0.99), 3);
    rows += t.row(time, r.x, r.z, p.radius[i], p.temperature[i], local);
  }
  return rows;
}

// ---- defects.csv: with pores, every series row ---------------------------------------------------

inline Table defect_table() {
  using namespace cause;
  return Table("defects.csv", {{"time_s", clock}, {"pore", nullptr}, {"radius_m", size}, {"empty_sphere_radius_m", size},
                               {"void_volume_m3", size}, {"void_fraction", size}});
}

// Each pore: the largest empty sphere at its centre and the void inside the original pore sphere.
template <class Sim>
std::string defect_rows(const Table& t, double time, const Sim& sim, const std::vector<tms::Pore>& pores) {
  std::string rows;
  for (std::size_t k = 0; k < pores.size(); ++k) {
    const auto& q = pores[k];
    const double empty = tms::nearest_surface_distance(sim, q.centre);
    const double solid = tms::local_solid_fraction(sim, q.centre, q.radius);
    rows += t.row(time, k, q.radius, std::max(0.0, empty), (1.0 - solid) * tms::sphere_volume(q.radius), 1.0 - solid);
  }
  return rows;
}

// ---- the particle state, before a snapshot or a checkpoint ---------------------------------------

// Throws NonFiniteValue naming the first particle with a non-finite position, radius, velocity,
// angular velocity or temperature: such a state is never written.
inline void check_state(const tms::ParticleSet& p) {
  auto finite = [](const tms::Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char* bad = !finite(p.position[i]) || !std::isfinite(p.radius[i])                  ? "position"
                      : (!p.velocity.empty() && !finite(p.velocity[i])) ||
                              (!p.angular_velocity.empty() && !finite(p.angular_velocity[i])) ? "velocity"
                      : !p.temperature.empty() && !std::isfinite(p.temperature[i])            ? "temperature"
                                                                                               : nullptr;
    if (!bad) continue;
    const std::string what = std::string("particle ") + std::to_string(i) + "'s " + bad;
    throw NonFiniteValue(what + " is not finite", what, std::string(bad) == "temperature" ? cause::heat : cause::motion);
  }
}

}  // namespace fire
