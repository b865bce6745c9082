// tms/io/scenario_wall.hpp: one wall of a firing scenario, a [[walls]] table of its TOML (tms-fire),
// as SI numbers with their defaults. Its keys, their ranges and its checks are in
// tms/io/scenario_walls.hpp; the library's walls it becomes are tms/walls/ (docs/walls.md).
#pragma once

#include <string>
#include <vector>

namespace tms {

struct ScenarioWall {
  std::string shape = "plane";            // "plane", "disc", "rectangle" or "cylinder"
  std::vector<double> point{0, 0, 0};     // a plane's point; a disc's or rectangle's centre; a cylinder's axis point [m]
  std::vector<double> normal{0, 0, 1};    // a flat wall's face normal (toward the particles); a cylinder's axis
  std::vector<double> axis{1, 0, 0};      // a rectangle's direction of its sides of `length`
  double radius = 0;                      // disc, cylinder [m]
  double length = 0;                      // rectangle [m]; cylinder along its axis from `point` (0: infinite) [m]
  double width = 0;                       // rectangle [m]
  std::string side = "inside";            // cylinder: where the particles are, "inside" or "outside"
  std::string place = "given";            // "given", or "touching": moved onto the body (fire_walls.hpp)
  std::string motion = "fixed";           // "fixed", "velocity" or "pressure"
  std::vector<double> velocity{0, 0, 0};  // motion = "velocity" [m/s]
  double pressure = 0;                    // motion = "pressure": target P [Pa]
  double approach_speed = 1e-6;           // motion = "pressure": v_0, its speed when nothing resists [m/s]
  double mass = 0;                        // motion = "pressure": M [kg] (0: overdamped)
  double area = 0;                        // motion = "pressure": A [m^2] (0: a disc's or rectangle's own)
  std::string thermal = "adiabatic";      // "adiabatic" or "isothermal"
  double temperature = 0;                 // isothermal T_w [K]; 0: "hold", the furnace's hold temperature
  double conductivity = 32.9;             // isothermal kappa_w [W/(m K)]
  double youngs_modulus = 3.8e11;         // [Pa]; 0: "rigid"
  double poisson_ratio = 0.23;
  double friction = 0.5;                  // Coulomb mu between powder and wall (< 0: no limit)
  bool sinters = false;                   // the powder sinters to it (TMS law), or only rests and slides (Hertz-Mindlin)
};

}  // namespace tms
