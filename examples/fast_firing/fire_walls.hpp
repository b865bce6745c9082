// fire_walls.hpp: a scenario's [[walls]] (tms/io/scenario_wall.hpp) as the library's walls
// (tms/walls/, docs/walls.md): the shapes placed where the scenario says or against the green body,
// their motion and thermal condition, and the law table's entries between the powders and the walls'
// materials. A scenario with walls runs as tms::Materials<4> (powders 0 and 1, wall materials 2 and
// 3) with tms::Walls<Plane, Disc, Rectangle, CylinderWall>; one without runs as before, without them.
// No toml++ (nvcc compiles this).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include <tms/core/particles.hpp>
#include <tms/io/scenario.hpp>
#include <tms/walls/cylinder.hpp>
#include <tms/walls/disc.hpp>
#include <tms/walls/plane.hpp>
#include <tms/walls/rectangle.hpp>
#include <tms/walls/walls.hpp>

#include "fire_model.hpp"
#include "fire_tables.hpp"

namespace fire {

using WallShapes = tms::Walls<tms::Plane, tms::Disc, tms::Rectangle, tms::CylinderWall>;
using FireWallSet = tms::WallSet<tms::Plane, tms::Disc, tms::Rectangle, tms::CylinderWall>;
inline constexpr int wall_material_slots = 2;  // law-table materials for the walls, after the two powders

// A placed wall's offset from its scenario: a flat wall's shift along its unit normal, or a
// cylinder's radius [m] (kept in the checkpoint, so that a resumed run has the walls it started with).
// An outside cylinder placed "touching" around an axis that the body surrounds has no radius: a
// tms::ScenarioError naming `where` (the scenario file) and the wall.
inline std::vector<double> place_walls(const tms::Scenario& sc, const tms::ParticleSet& body, double R0, const std::string& where) {
  std::vector<double> out;
  const double depth = 0.01 * R0;  // the outermost particles' overlap with a wall placed "touching"
  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    const tms::ScenarioWall& w = sc.walls[k];
    const tms::Vec3 p{w.point[0], w.point[1], w.point[2]};
    tms::Vec3 n{w.normal[0], w.normal[1], w.normal[2]};
    n = (1.0 / tms::norm(n)) * n;
    if (w.place != "touching" || body.size() == 0) {
      out.push_back(w.shape == "cylinder" ? w.radius : 0.0);
      continue;
    }
    if (w.shape == "cylinder") {  // inside: the farthest particle's outer side; outside: the nearest's inner side
      double r = w.side == "inside" ? 0.0 : HUGE_VAL;
      for (std::size_t i = 0; i < body.size(); ++i) {
        const tms::Vec3 d = body.position[i] - p;
        const double rho = tms::norm(d - tms::dot(d, n) * n);
        r = w.side == "inside" ? std::max(r, rho + body.radius[i]) : std::min(r, rho - body.radius[i]);
      }
      if (w.side == "outside" && !(r + depth > 0))
        tms::detail::scenario_fail(where, tms::detail::wall_label(sc, k) + ": place = \"touching\" with side = \"outside\" fits a pin inside the "
                                              "body's innermost particles, but the body surrounds its axis (a particle's surface reaches " +
                                              detail::g(-r) + " m beyond it): no radius > 0 fits; move point (the axis) "
                                              "off the body or into a hole of it, or give side = \"inside\"");
      out.push_back(w.side == "inside" ? r - depth : r + depth);
    } else {  // the lowest particle above the face along n, 1 % of R0 into it
      double lowest = HUGE_VAL;
      for (std::size_t i = 0; i < body.size(); ++i) lowest = std::min(lowest, tms::dot(body.position[i] - p, n) - body.radius[i]);
      out.push_back(lowest + depth);
    }
  }
  return out;
}

// Each wall's law-table material: 2 or 3, the distinct (E, nu, mu, sinters) in the file's order.
inline std::vector<int> wall_materials(const tms::Scenario& sc) {
  std::vector<int> m;
  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    int id = -1;
    for (std::size_t j = 0; j < k && id < 0; ++j) {
      const tms::ScenarioWall &a = sc.walls[j], &b = sc.walls[k];
      if (a.youngs_modulus == b.youngs_modulus && a.poisson_ratio == b.poisson_ratio && a.friction == b.friction &&
          a.sinters == b.sinters)
        id = m[j];
    }
    m.push_back(id >= 0 ? id : m.empty() ? 2 : *std::max_element(m.begin(), m.end()) + 1);
  }
  return m;
}

inline double wall_temperature(const tms::Scenario& sc, const tms::ScenarioWall& w) {
  return w.temperature > 0 ? w.temperature : sc.furnace.hold_temperature;
}

// The walls as the run starts (placement: place_walls's).
inline FireWallSet make_walls(const tms::Scenario& sc, const std::vector<double>& placement) {
  FireWallSet set;
  const std::vector<int> material = wall_materials(sc);
  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    const tms::ScenarioWall& w = sc.walls[k];
    auto vec = [](const std::vector<double>& v) { return tms::Vec3{v[0], v[1], v[2]}; };
    tms::Vec3 n = vec(w.normal);
    n = (1.0 / tms::norm(n)) * n;
    const tms::Vec3 p = vec(w.point) + (w.shape == "cylinder" ? 0.0 : placement[k]) * n;
    tms::WallMotion motion;
    if (w.motion == "velocity") motion = tms::WallMotion::moving(vec(w.velocity));
    if (w.motion == "pressure")
      motion = tms::WallMotion::pressure_controlled({.pressure = w.pressure, .area = w.area, .approach_speed = w.approach_speed,
                                                     .mass = w.mass});
    const tms::WallThermal thermal = w.thermal == "isothermal"
                                         ? tms::WallThermal::isothermal(wall_temperature(sc, w), w.conductivity)
                                         : tms::WallThermal::adiabatic();
    const int m = material[k];
    if (w.shape == "plane") set.add(tms::Plane{p, n}, motion, m, thermal);
    if (w.shape == "disc") set.add(tms::Disc{p, n, w.radius}, motion, m, thermal);
    if (w.shape == "rectangle") set.add(tms::Rectangle{p, n, vec(w.axis), w.length, w.width}, motion, m, thermal);
    if (w.shape == "cylinder")
      set.add(tms::CylinderWall{p, n, placement[k], w.length,
                                w.side == "inside" ? tms::CylinderWall::inside : tms::CylinderWall::outside},
              motion, m, thermal);
  }
  return set;
}

// The walls against the green body as the run starts (the dry run checks it too): no particle's centre
// on or behind the surface of a plane or a cylinder (a half-space pushes such a particle back through
// the body: docs/walls.md), and no wall moving by more per step than the particles may (the guard's
// max_step_displacement of the smallest radius), or it passes through them between two steps.
// Throws tms::ScenarioError naming `where` (the scenario file), the wall, the key, the value and the
// allowed value.
inline void check_walls_at_start(const tms::Scenario& sc, const FireWallSet& walls, const tms::ParticleSet& body, double dt,
                                 double max_step_displacement, const std::string& where) {
  using tms::detail::format_number;
  if (body.size() == 0) return;
  const double step = max_step_displacement * *std::min_element(body.radius.begin(), body.radius.end());  // [m]
  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    const tms::ScenarioWall& w = sc.walls[k];
    auto fail = [&](const std::string& what) { tms::detail::scenario_fail(where, tms::detail::wall_label(sc, k) + ": " + what); };
    std::size_t behind = 0, worst = 0;
    double depth = 0;  // the worst particle's distance behind the surface [m]
    walls.visit(static_cast<int>(k), [&](const auto& wall) {
      using S = std::remove_cvref_t<decltype(wall.shape)>;
      for (std::size_t i = 0; i < body.size(); ++i) {
        const double d = S::nearest(wall.shape, body.position[i]).distance;  // < 0 only for a half-space
        if (d > 0) continue;
        if (behind++ == 0 || -d > depth) worst = i, depth = 0.0 - d;  // +0 for a centre on the surface
      }
    });
    if (behind > 0) {
      const tms::Vec3& x = body.position[worst];
      fail(std::to_string(behind) + " of the " + std::to_string(body.size()) + " particles start with their centres on or " +
           (w.shape == "cylinder" ? (w.side == "inside" ? "outside its surface" : "inside its surface") : "behind it") +
           " (particle " + std::to_string(worst + 1) + " at (" + detail::g(x.x) + ", " + detail::g(x.y) + ", " + detail::g(x.z) +
           ") m, " + detail::g(depth) + " m beyond it); a " + w.shape +
           " holds the particles on one side (" + (w.shape == "cylinder" ? "its side" : "the side its normal points to") +
           ") and would push these through the body: move point" + (w.shape == "cylinder" ? ", radius or side" : " or normal") +
           ", or give place = \"touching\"");
    }
    const double speed = w.motion == "velocity" ? tms::detail::vector_norm(w.velocity) : w.motion == "pressure" ? w.approach_speed : 0.0;
    if (speed * dt > step) {
      const bool velocity = w.motion == "velocity";
      const std::string value = velocity ? "velocity = [" + format_number(w.velocity[0]) + ", " + format_number(w.velocity[1]) + ", " +
                                               format_number(w.velocity[2]) + "] m/s"
                                         : "approach_speed = " + format_number(w.approach_speed) + " m/s";
      fail(value + " moves the wall " + detail::g(speed * dt) + " m in a step of " + detail::g(dt) + " s, more than a particle may " +
           "move in one (" + detail::g(max_step_displacement) + " of the smallest radius, " + detail::g(step) +
           " m): it would pass through the particles; allowed: " + (velocity ? "|velocity|" : "approach_speed") + " <= " +
           detail::g(step / dt) + " m/s at this time step (or lower [time] time_step)");
    }
  }
}

// The law table of a run with walls: the powders' pairs as make_laws<2>, each (powder, wall material)
// from the wall's E, nu and mu (a wall that does not sinter: the TMS law that never leaves its elastic
// regime, Hertz-Mindlin), the walls' own pairs (never met) the powder's.
inline tms::PairTable<Law::Params, 2 + wall_material_slots> make_wall_laws(const tms::Scenario& s) {
  const double E[2] = {s.material.youngs_modulus, s.powder2.youngs_modulus};
  const double nu[2] = {s.material.poisson_ratio, s.powder2.poisson_ratio};
  const std::vector<int> material = wall_materials(s);
  return tms::PairTable<Law::Params, 2 + wall_material_slots>::mixed([&](int a, int b) {
    if (a >= 2 && b >= 2) return make_law(s);
    if (a < 2 && b < 2) return make_law(s, E[a], nu[a], E[b], nu[b]);
    const int powder = std::min(a, b), id = std::max(a, b);
    const auto it = std::find(material.begin(), material.end(), id);
    if (it == material.end()) return make_law(s);  // a slot no wall uses
    const tms::ScenarioWall& w = s.walls[static_cast<std::size_t>(it - material.begin())];
    Law::Params p = make_law(s, E[powder], nu[powder], w.youngs_modulus > 0 ? w.youngs_modulus : HUGE_VAL, w.poisson_ratio, w.friction);
    if (!w.sinters) p.selector.minimum_temperature = 1e30;  // never sinters: elastic contact with friction only
    return p;
  });
}

// The walls in the start-up report, one line each.
template <class Sim>
std::string wall_report(const tms::Scenario& sc, const Sim& sim, const std::vector<double>& placement) {
  std::string out;
  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    const tms::ScenarioWall& w = sc.walls[k];
    const tms::WallReport r = sim.walls().report(static_cast<int>(k));
    out += "  wall " + std::to_string(k + 1) + ": " + w.shape + (w.shape == "cylinder" ? " (" + w.side + ")" : std::string()) +
           " at (" + detail::g(r.position.x) + ", " + detail::g(r.position.y) + ", " + detail::g(r.position.z) + ") m";
    if (w.shape == "cylinder") out += ", radius " + detail::g(placement[k]) + " m";
    out += w.place == "touching" ? ", placed touching the body" : "";
    out += "; " + (w.motion == "pressure" ? "punch at " + detail::g(w.pressure * 1e-6) + " MPa (v_0 = " + detail::g(w.approach_speed) + " m/s)"
                                          : w.motion);
    out += "; " + (w.thermal == "isothermal" ? "isothermal at " + detail::g(wall_temperature(sc, w)) + " K" : std::string("adiabatic"));
    out += std::string("; ") + (w.sinters ? "the powder sinters to it" : "the powder slides on it (mu = " + detail::g(w.friction) + ")");
    out += "; " + std::to_string(r.contacts) + " particles touch it\n";
  }
  return out;
}

}  // namespace fire
