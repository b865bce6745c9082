// tms/io/scenario_walls.hpp: the keys of a [[walls]] table (tms/io/scenario_wall.hpp), declared once
// like every scenario key (visit_wall_fields: name, unit, range, doc line), so that reading, writing
// and the documentation table walk one list; and the checks of each wall across its keys and against
// the scenario. Host only, no toml++. tms/io/scenario.hpp includes it.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tms/io/scenario.hpp"
#include "tms/io/scenario_wall.hpp"

namespace tms {

// Calls f(const detail::ScenarioField&) for every key of one wall, in file order (section "walls").
template <class F>
void visit_wall_fields(ScenarioWall& w, F&& f) {
  using detail::ScenarioField;
  const double inf = HUGE_VAL;
  auto num = [&](const char* key, auto* ref, const char* unit, double lo, double hi, bool lo_open, bool hi_open,
                 const char* doc, const char* word = nullptr) {
    ScenarioField x{"walls", key, ref, unit, lo, hi, lo_open, hi_open, nullptr, doc, word};
    f(static_cast<const ScenarioField&>(x));
  };
  auto str = [&](const char* key, std::string* ref, const char* choices, const char* doc) {
    ScenarioField x{"walls", key, ref, "", -inf, inf, false, false, choices, doc};
    f(static_cast<const ScenarioField&>(x));
  };
  str("shape", &w.shape, "plane|disc|rectangle|cylinder", "the wall's shape (tms::Plane, Disc, Rectangle, CylinderWall)");
  num("point", &w.point, "m", -1, 1, false, false, "[x, y, z]: a plane's point, a disc's or rectangle's centre, a cylinder's axis point (a finite one starts there); the generated body's axis is z through x = y = 0, from z = 0 up");
  num("normal", &w.normal, "", -1, 1, false, false, "[x, y, z]: a flat wall's face normal, toward the particles (a punch presses along it); a cylinder's axis");
  num("axis", &w.axis, "", -1, 1, false, false, "[x, y, z]: a rectangle's direction of its sides of `length`");
  num("radius", &w.radius, "m", 0, 1, false, false, "a disc's or a cylinder's radius (a cylinder placed \"touching\" may leave it 0)");
  num("length", &w.length, "m", 0, 1, false, false, "a rectangle's side along `axis`; a cylinder's length from `point` along its axis (0: infinite)");
  num("width", &w.width, "m", 0, 1, false, false, "a rectangle's other side");
  str("side", &w.side, "inside|outside", "a cylinder's side the particles are on");
  str("place", &w.place, "given|touching", "where the wall starts: as given, or moved along its normal (a cylinder: its radius set) to meet the body's outermost particles 1 % of R0 deep");
  str("motion", &w.motion, "fixed|velocity|pressure", "fixed, a prescribed velocity, or a punch holding `pressure` (flat walls)");
  num("velocity", &w.velocity, "m/s", -10, 10, false, false, "[x, y, z] when motion = \"velocity\"");
  num("pressure", &w.pressure, "Pa", 0, 1e10, false, false, "a punch's target pressure P (motion = \"pressure\")");
  num("approach_speed", &w.approach_speed, "m/s", 0, 10, true, false, "a punch's speed v_0 while nothing resists it (its dashpot c = P A / v_0; docs/walls.md for its stability)");
  num("mass", &w.mass, "kg", 0, 1e6, false, false, "a punch's mass M (0: overdamped)");
  num("area", &w.area, "m^2", 0, 1, false, false, "the area a punch's pressure acts on (0: a disc's or rectangle's own; a plane needs one)");
  str("thermal", &w.thermal, "adiabatic|isothermal", "no heat through the wall, or a wall at `temperature` conducting to the particles it touches");
  num("temperature", &w.temperature, "K", 0, limits::melting_temperature, true, false, "an isothermal wall's T_w, or \"hold\": the furnace's hold temperature", "hold");
  num("conductivity", &w.conductivity, "W/(m K)", 1e-3, 3000, false, false, "an isothermal wall's kappa_w (the contact's kappa is the harmonic mean with the particle's)");
  num("youngs_modulus", &w.youngs_modulus, "Pa", 1e6, 1.2e12, false, false, "the wall's E (the pair's E* mixes it with the powder's), or \"rigid\"", "rigid");
  num("poisson_ratio", &w.poisson_ratio, "", -1, 0.5, true, true, "the wall's nu");
  num("friction", &w.friction, "", -1, 10, false, false, "Coulomb mu between the powder and the wall (< 0: no limit)");
  ScenarioField s{"walls", "sinters", &w.sinters, "", -inf, inf, false, false, nullptr,
                  "the powder sinters to the wall (a substrate of its kind: the TMS law), or only rests and slides on it (Hertz-Mindlin)"};
  f(static_cast<const ScenarioField&>(s));
}

namespace detail {
// The wall keys' rows of the reference table (`walls.key`, the defaults of a ScenarioWall).
inline std::string wall_reference_rows() {
  ScenarioWall w;
  std::string out;
  visit_wall_fields(w, [&](const ScenarioField& f) {
    const std::string value = format_value(f, [](const std::string& v) { return "\"" + v + "\""; });
    out += "| `walls." + std::string(f.key) + "` | `" + value + "` | " + f.unit + " | " + range_text(f) + " | " + f.doc + " |\n";
  });
  return out;
}
inline bool is_flat_wall(const ScenarioWall& w) { return w.shape != "cylinder"; }

// The first key given (other than its default) that this wall's shape, motion or thermal condition
// does not use, as a message ("" if none): it would be ignored, so it is refused.
inline std::string unused_wall_key(const ScenarioWall& w) {
  struct Use {
    const char* key;
    const char* whose;
    bool used;
  };
  const bool disc = w.shape == "disc", rectangle = w.shape == "rectangle", cylinder = w.shape == "cylinder";
  const bool punch = w.motion == "pressure";
  const Use uses[] = {
      {"axis", "a rectangle's", rectangle},
      {"radius", "a disc's or a cylinder's", disc || cylinder},
      {"length", "a rectangle's or a cylinder's", rectangle || cylinder},
      {"width", "a rectangle's", rectangle},
      {"side", "a cylinder's", cylinder},
      {"velocity", "motion = \"velocity\"'s", w.motion == "velocity"},
      {"pressure", "a punch's (motion = \"pressure\")", punch},
      {"approach_speed", "a punch's (motion = \"pressure\")", punch},
      {"mass", "a punch's (motion = \"pressure\")", punch},
      {"area", "a punch's (motion = \"pressure\")", punch},
      {"temperature", "an isothermal wall's (thermal = \"isothermal\")", w.thermal == "isothermal"},
      {"conductivity", "an isothermal wall's (thermal = \"isothermal\")", w.thermal == "isothermal"},
  };
  std::vector<std::string> given, defaults;  // every key's value as TOML, in visit order
  ScenarioWall a = w, b;
  auto text = [](std::vector<std::string>& out) {
    return [&out](const ScenarioField& f) { out.push_back(f.key + std::string("=") + format_value(f, [](const std::string& v) { return "\"" + v + "\""; })); };
  };
  visit_wall_fields(a, text(given));
  visit_wall_fields(b, text(defaults));
  for (const Use& u : uses) {
    if (u.used) continue;
    const std::string prefix = u.key + std::string("=");
    for (std::size_t k = 0; k < given.size(); ++k)
      if (given[k].rfind(prefix, 0) == 0 && given[k] != defaults[k])
        return u.key + std::string(" = ") + given[k].substr(prefix.size()) + " is " + u.whose + " key; this wall is a " + w.shape +
               " with motion = \"" + w.motion + "\" and thermal = \"" + w.thermal + "\" (leave the key out)";
  }
  return "";
}
// "[[walls]] 2 (disc)": wall k (from 0) as the scenario file numbers it, for messages.
inline std::string wall_label(const Scenario& sc, std::size_t k) {
  return "[[walls]] " + std::to_string(k + 1) + " (" + sc.walls[k].shape + ")";
}
inline double vector_norm(const std::vector<double>& v) { return v.size() == 3 ? std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) : 0.0; }
}  // namespace detail

// Each wall's keys against each other and the scenario; messages name the wall (its number from 1 in
// the file's order), the keys and the values.
inline void validate_walls(const Scenario& sc, const std::string& where) {
  using detail::format_number;
  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    const ScenarioWall& w = sc.walls[k];
    const std::string who = detail::wall_label(sc, k);
    auto fail = [&](const std::string& what) { detail::scenario_fail(where, who + ": " + what); };
    for (const auto& [key, v] : {std::pair{"point", &w.point}, std::pair{"normal", &w.normal}, std::pair{"axis", &w.axis},
                                 std::pair{"velocity", &w.velocity}})
      if (v->size() != 3)
        fail(std::string(key) + " has " + std::to_string(v->size()) + " numbers; allowed: three, [x, y, z]");
    if (!(detail::vector_norm(w.normal) > 1e-9)) fail("normal = [0, 0, 0] has no direction; give e.g. [0, 0, 1]");
    if (w.shape == "rectangle") {
      const double c = w.axis[0] * w.normal[1] - w.axis[1] * w.normal[0], a = w.axis[1] * w.normal[2] - w.axis[2] * w.normal[1],
                   b = w.axis[2] * w.normal[0] - w.axis[0] * w.normal[2];
      if (!(std::sqrt(a * a + b * b + c * c) > 1e-9 * detail::vector_norm(w.axis))) fail("axis must not be parallel to normal (or zero)");
      if (!(w.length > 0) || !(w.width > 0))
        fail("length = " + format_number(w.length) + " m and width = " + format_number(w.width) + " m must both be > 0");
    }
    if (w.shape == "disc" && !(w.radius > 0)) fail("radius = " + format_number(w.radius) + " m must be > 0 for a disc");
    if (w.shape == "cylinder" && !(w.radius > 0) && w.place != "touching")
      fail("radius = " + format_number(w.radius) + " m must be > 0, or place = \"touching\" to fit the cylinder to the body");
    if (w.motion == "pressure") {
      if (!detail::is_flat_wall(w)) fail("motion = \"pressure\" needs a flat wall (plane, disc or rectangle): a punch presses along its face normal");
      if (!(w.pressure > 0)) fail("motion = \"pressure\" needs pressure > 0 Pa (pressure = " + format_number(w.pressure) + ")");
      if (w.shape == "plane" && !(w.area > 0)) fail("a pressure-controlled plane needs area > 0 m^2 (a plane has no area of its own)");
      const double own = w.shape == "disc" ? std::numbers::pi * w.radius * w.radius : w.length * w.width;
      if (w.shape != "plane" && !(w.area > 0) && !(own > 0))
        fail("a punch's pressure needs an area > 0 m^2, and this " + w.shape + "'s own is " + format_number(own) +
             " m^2 (radius, or length times width, too small): give area, or a larger " + (w.shape == "disc" ? "radius" : "length and width"));
    }
    if (const std::string unused = detail::unused_wall_key(w); !unused.empty()) fail(unused);
    if (w.thermal == "isothermal") {
      const double T = w.temperature > 0 ? w.temperature : sc.furnace.hold_temperature;
      if (sc.material.properties == "alumina" && (T < limits::alumina_min_temperature || T > limits::alumina_max_temperature))
        fail("temperature = " + format_number(T) + " K is outside the range of the alumina correlations, [" +
             format_number(limits::alumina_min_temperature) + ", " + format_number(limits::alumina_max_temperature) +
             "] K (the particles it touches go to its temperature); give [material] properties = \"constant\" for others");
    }
  }
  std::size_t materials = 0;  // distinct wall materials (fire_walls.hpp gives them two slots of the law table)
  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    bool seen = false;
    for (std::size_t j = 0; j < k && !seen; ++j) {
      const ScenarioWall &a = sc.walls[j], &b = sc.walls[k];
      seen = a.youngs_modulus == b.youngs_modulus && a.poisson_ratio == b.poisson_ratio && a.friction == b.friction &&
             a.sinters == b.sinters;
    }
    materials += !seen;
  }
  if (materials > 2)
    detail::scenario_fail(where, "the [[walls]] have " + std::to_string(materials) + " different materials (youngs_modulus, "
                                 "poisson_ratio, friction, sinters); allowed: at most 2");
}

}  // namespace tms
