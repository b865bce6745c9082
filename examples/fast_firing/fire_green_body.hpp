// fire_green_body.hpp: the green body tms-fire fires, generated (force-biased packing) or read from a
// particle CSV, with its defects and its outer layer, at T_0. A read body is checked as a generated one
// never needs to be: a regular file, at most limits::max_particles particles, no particle far from the
// others; its temperature column, if any, is reported as not used (every particle starts at T_0).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <tms/analysis/density.hpp>
#include <tms/core/particles.hpp>
#include <tms/io/particle_csv.hpp>
#include <tms/io/scenario.hpp>
#include <tms/sample/defects.hpp>
#include <tms/sample/outer_layer.hpp>
#include <tms/sample/packing.hpp>

#include "fire_tables.hpp"

namespace fire {

struct GreenBody {
  tms::ParticleSet particles;
  std::vector<tms::Pore> pores;
  tms::Cylinder cylinder;        // encloses the particles, axis through their centroid
  double unscaled_radius = 0;    // R0
  std::string report;
};

namespace detail {

// The header line of a particle CSV (the first line that is neither blank nor a comment).
inline std::string csv_header(const std::filesystem::path& path) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos && line[line.find_first_not_of(" \t\r")] != '#') return line;
  return {};
}

inline tms::ParticleSet read_sample_file(const tms::Scenario& s, std::ostream& rep) {
  const auto& a = s.sample;
  std::error_code ec;
  const auto status = std::filesystem::status(a.file, ec);
  if (!std::filesystem::exists(status))
    throw std::runtime_error("[sample] file = " + a.file + ": no such file (a relative path is taken relative to the scenario "
                             "file, or to the working folder without one)");
  if (!std::filesystem::is_regular_file(status))
    throw std::runtime_error("[sample] file = " + a.file + " is not a regular file (a folder or a device): give a particle CSV");
  tms::ParticleSet p = tms::io::read_particle_csv(a.file, s.furnace.initial_temperature);
  if (p.size() < 2) throw std::runtime_error(a.file + ": needs at least 2 particles");
  if (static_cast<double>(p.size()) > tms::limits::max_particles)
    throw std::runtime_error(a.file + ": " + std::to_string(p.size()) + " particles; allowed: at most " +
                             tms::detail::format_number(tms::limits::max_particles) + " (what fits the memory)");
  // one powder: a second is generated ([powder2]), and with [[walls]] the materials after it are the walls'
  for (std::size_t i = 0; i < p.material.size(); ++i)
    if (p.material[i] != 0)
      throw std::runtime_error(a.file + ": particle " + std::to_string(i + 1) + " of the file has material " +
                               std::to_string(p.material[i]) + "; a read body is of one powder: allowed: 0 (or no material column)");
  rep << "read " << p.size() << " particles from " << a.file << "\n";
  std::string header = csv_header(a.file);
  for (char& c : header) c = c == ' ' || c == '\t' || c == '\r' ? ',' : c;
  if (("," + header + ",").find(",temperature,") != std::string::npos)
    rep << "note: the temperature column of " << a.file << " is not used: every particle starts at [furnace] "
        << "initial_temperature = " << tms::detail::format_number(s.furnace.initial_temperature) << " K\n";
  return p;
}

// A green body fills a good part of the cylinder that encloses it (a generated one 0.05 to 0.74,
// [sample] packing_fraction); a particle far from the others (a unit mix-up in one line) makes that
// cylinder huge, the sample's size meaningless and the densities NaN.
inline void check_compact(const tms::ParticleSet& p, const tms::Cylinder& c, double cx, double cy, const std::string& file) {
  double solid = 0;
  for (double r : p.radius) solid += tms::sphere_volume(r);
  const double fraction = solid / (3.14159265358979323846 * c.radius * c.radius * c.height);
  if (fraction >= 0.05) return;  // NaN and inf fall through
  std::size_t far = 0;
  double far_d = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const tms::Vec3 x = p.position[i];
    const double d = std::hypot(x.x - cx, x.y - cy, x.z - c.centre.z);
    if (!(d <= far_d)) far = i, far_d = d;
  }
  throw std::runtime_error(file + ": the particles fill only " + fixed("%.3g", fraction) + " of the cylinder that encloses them (diameter " +
                           fixed("%.3g", 2 * c.radius) + " m, height " + fixed("%.3g", c.height) +
                           " m); a green body fills at least 0.05. Is a particle far from the others? The farthest from the "
                           "centroid is particle " + std::to_string(far + 1) + " of the file, at " + fixed("%.3g", far_d) + " m");
}

// Pores, with messages in the scenario's keys.
inline std::vector<tms::Pore> place_pores(const tms::Scenario& s, const tms::Cylinder& c0) {
  const auto& a = s.sample;
  tms::DefectSpec d;
  d.container = tms::Container::cylinder(c0.radius, c0.height);
  d.count = static_cast<std::size_t>(a.defect_count);
  d.min_radius = a.defect_radius_min;
  d.max_radius = a.defect_radius_max;
  d.seed = static_cast<std::uint64_t>(a.defect_seed);
  if (!(a.defect_radius_max < d.container.inner_size()))
    throw tms::ScenarioError("[sample] defect_radius_max = " + tms::detail::format_number(a.defect_radius_max) +
                             " m: a pore that large does not fit in the sample (largest sphere radius " +
                             tms::detail::format_number(d.container.inner_size()) + " m)");
  try {
    return tms::place_pores(d);
  } catch (const std::runtime_error&) {
    throw tms::ScenarioError("[sample] defect_count = " + std::to_string(a.defect_count) + " pores of radius " +
                             tms::detail::format_number(a.defect_radius_min) + " to " + tms::detail::format_number(a.defect_radius_max) +
                             " m do not fit in the sample without intersecting; use fewer (defect_count) or smaller pores "
                             "(defect_radius_min, defect_radius_max)");
  }
}

}  // namespace detail

template <class B>
GreenBody make_green_body(const B& backend, const tms::Scenario& s) {
  GreenBody gb;
  std::ostringstream rep;
  const auto& a = s.sample;
  if (a.source == "file") {
    gb.particles = detail::read_sample_file(s, rep);
    double mean = 0;
    for (double r : gb.particles.radius) mean += r;
    mean /= static_cast<double>(gb.particles.size());
    gb.unscaled_radius = mean / a.radius_scale;
    if (s.time.skin >= gb.unscaled_radius)
      throw tms::ScenarioError("[time] skin = " + tms::detail::format_number(s.time.skin) + " m must be below the particle radius R0 = " +
                               tms::detail::format_number(gb.unscaled_radius) + " m of " + a.file +
                               " (a wider skin lists far more pairs than touch; 0: automatic)");
  } else {
    tms::PackingSpec spec;
    spec.container = tms::Container::cylinder(0.5 * a.diameter, a.height);
    spec.radius = a.particle_radius;
    spec.packing_fraction = a.packing_fraction;
    spec.radius_scale = a.radius_scale;
    if (a.relax_overlap > 0) spec.max_overlap = a.relax_overlap;
    spec.seed = static_cast<std::uint64_t>(a.seed);
    spec.second_volume_fraction = s.powder2.volume_fraction;
    spec.second_radius = s.powder2.particle_radius;
    tms::PackingReport pr;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      gb.particles = tms::generate_packing(backend, spec, &pr);
    } catch (const std::runtime_error& e) {  // did not relax: the message in the scenario's keys
      throw std::runtime_error(std::string(e.what()) + "\n[sample] packing_fraction = " +
                               tms::detail::format_number(a.packing_fraction) +
                               " is too close to jamming for this cylinder: lower packing_fraction (a small cylinder packs "
                               "looser: walls), or make diameter and height larger");
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    gb.unscaled_radius = a.particle_radius;
    rep << "generated " << pr.particles << " particles in " << detail::fixed("%.1f", wall) << " s (" << pr.iterations
        << " iterations): packing fraction " << detail::fixed("%.4f", pr.packing_fraction) << ", largest overlap "
        << detail::fixed("%.4f", 100 * pr.max_overlap_scaled) << " % of the diameter\n";
    if (s.powder2.volume_fraction > 0) {
      std::size_t second = 0;
      for (int m : gb.particles.material) second += m == 1;
      rep << "two powders: " << gb.particles.size() - second << " of R0 = " << tms::detail::format_number(a.particle_radius)
          << " m (material 0), " << second << " of R0 = " << tms::detail::format_number(s.powder2.particle_radius)
          << " m (material 1, " << detail::fixed("%.3g", 100 * s.powder2.volume_fraction) << " % of the solid volume)\n";
    }
  }
  gb.particles.complete(s.furnace.initial_temperature);
  for (auto& T : gb.particles.temperature) T = s.furnace.initial_temperature;
  for (auto& f : gb.particles.flags) f &= ~(tms::flag::outer | tms::flag::defect);
  double cx = 0, cy = 0;
  for (const auto& x : gb.particles.position) cx += x.x, cy += x.y;
  cx /= static_cast<double>(gb.particles.size()), cy /= static_cast<double>(gb.particles.size());
  gb.cylinder = tms::bounding_cylinder(gb.particles, cx, cy);
  if (a.source == "file") detail::check_compact(gb.particles, gb.cylinder, cx, cy, a.file);
  if (a.defect_count > 0) {
    const tms::Cylinder c0 = gb.cylinder;
    if (std::abs(cx) > 0.05 * c0.radius || std::abs(cy) > 0.05 * c0.radius || std::abs(c0.centre.z - 0.5 * c0.height) > 0.05 * c0.height)
      throw std::runtime_error("[sample] defect_count > 0 needs the sample's cylinder axis at x = y = 0 and its base at z = 0 "
                               "(as generated samples are)");
    const tms::DefectReport dr = tms::remove_inside(gb.particles, detail::place_pores(s, c0), tms::Container::cylinder(c0.radius, c0.height).volume());
    gb.pores = dr.pores;
    rep << "defects: " << dr.pores.size() << " pores removed " << dr.removed << " particles (porosity added "
        << detail::fixed("%.4f", dr.porosity_added) << "), " << dr.flagged << " flagged\n";
    if (gb.particles.size() < 2) throw std::runtime_error("[sample] the defects removed (almost) every particle");
    gb.cylinder = tms::bounding_cylinder(gb.particles, cx, cy);
  }
  if (a.outer_layer == "paper" && tms::outer_layer_count(gb.cylinder, gb.unscaled_radius) > gb.particles.size())
    throw tms::ScenarioError("[sample] outer_layer = \"paper\": N_outer = A/(pi R0^2) = " +
                             std::to_string(tms::outer_layer_count(gb.cylinder, gb.unscaled_radius)) + " exceeds the " +
                             std::to_string(gb.particles.size()) + " particles of this small sample; use outer_layer = \"shell\"");
  const tms::OuterLayerReport orep = a.outer_layer == "shell" ? tms::mark_surface_shell(gb.particles, gb.cylinder)
                                                              : tms::mark_outer_layer(gb.particles, gb.cylinder, gb.unscaled_radius);
  rep << "outer layer (" << a.outer_layer << " rule): " << orep.outer << " particles (side " << orep.side << ", bases "
      << orep.base << ")\n";
  gb.report = rep.str();
  return gb;
}

}  // namespace fire
