// tms/walls/motion.hpp: how a wall moves. Walls translate (they do not turn), and their motion is
// advanced on the host once per step, after the particles, in the same order every run:
//
//   fixed      never moves;
//   velocity   a prescribed velocity (Simulation::walls().set_velocity changes it between steps);
//   pressure   a punch (a flat wall) that moves along its face normal n to hold a target pressure P
//              on its area A. Its dynamics, with the compressive load L = -F_wall . n that the
//              particles put on it (their force on the wall, the implicit sintering dashpots' included):
//
//                M ds''/dt'' = P A - L - c ds/dt,   c = P_0 A / v_0,
//
//              s the punch's travel along n (toward the particles), M its mass (0: an overdamped servo,
//              c ds/dt = P A - L), P_0 the pressure it was given and v_0 its approach speed: the speed
//              at which it closes in while nothing resists it. Integrated with the dashpot implicit:
//              v' = (M v + dt (P A - L)) / (M + c dt), s' = s + dt v'. The load follows the punch through
//              the bed's stiffness K [N/m], so the servo settles monotonically while K dt v_0 < P_0 A
//              (and chatters from step to step beyond 2 P_0 A), K the stiffness the punch meets within a
//              step: its own contacts' with the particles held still (the top layer's). Choose v_0 below
//              P_0 A / (K dt), or give the punch a mass: it is stable while K dt^2 < 4 (M + c dt), so
//              M >= K dt^2 / 4 lifts the limit (and then c sets how fast it comes to rest). A punch that
//              chatters (its speed swinging by more than v_0 / 2 back and forth 16 steps in a row) stops
//              the run with an InstabilityError that gives K and both remedies.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tms/core/guard.hpp"  // InstabilityError
#include "tms/core/vec3.hpp"

namespace tms {

// A punch's target and dynamics (see above). SI units.
struct PressureControl {
  double pressure = 0;        // target P [Pa], > 0 when the wall is added (Simulation::walls().set_pressure changes it)
  double area = 0;            // A [m^2]; 0: the shape's own (disc, rectangle); a plane's must be given
  double approach_speed = 0;  // v_0 [m/s] > 0: speed with nothing resisting; sets c = P_0 A / v_0
  double mass = 0;            // M [kg] >= 0 (0: overdamped)
};

struct WallMotion {
  enum class Kind : unsigned char { fixed, velocity, pressure };
  Kind kind = Kind::fixed;
  Vec3 velocity;            // Kind::velocity: [m/s]
  PressureControl control;  // Kind::pressure

  static WallMotion fixed() { return {}; }
  static WallMotion moving(const Vec3& v) {
    WallMotion m;
    m.kind = Kind::velocity;
    m.velocity = v;
    return m;
  }
  static WallMotion pressure_controlled(const PressureControl& c) {
    WallMotion m;
    m.kind = Kind::pressure;
    m.control = c;
    return m;
  }
  const char* kind_name() const {
    return kind == Kind::fixed ? "fixed" : (kind == Kind::velocity ? "velocity" : "pressure");
  }
};

// Where a wall is in its motion: what a checkpoint keeps of it.
struct WallMotionState {
  Vec3 displacement;     // translation since the start [m]
  Vec3 velocity;         // this step's velocity [m/s]
  double pressure = 0;   // a punch's current target P [Pa]
  double travel = 0;     // a punch's s along its face normal [m]
  double speed = 0;      // a punch's ds/dt [m/s]
  double load = 0;       // a punch's compressive load L of the last step [N]
  double speed_change = 0;  // a punch's last change of ds/dt [m/s] (the chatter guard)
  int chatter = 0;          // steps in a row its speed has swung back and forth
};

namespace detail {

// Refuses a motion out of range, naming the wall (`who`) and the value. area: the shape's own area
// (0 for an infinite plane); flat: whether the shape has a face normal.
inline void check_motion(const WallMotion& m, bool flat, double shape_area, const std::string& who) {
  auto fail = [&](const std::string& key, double v, const char* range) {
    throw std::invalid_argument(who + ": motion." + key + " = " + std::to_string(v) + " is out of range; allowed: " + range);
  };
  if (m.kind == WallMotion::Kind::velocity) {
    if (!std::isfinite(m.velocity.x) || !std::isfinite(m.velocity.y) || !std::isfinite(m.velocity.z))
      fail("velocity", m.velocity.x + m.velocity.y + m.velocity.z, "finite components (m/s)");
  } else if (m.kind == WallMotion::Kind::pressure) {
    if (!flat)
      throw std::invalid_argument(who + ": a pressure-controlled wall must be flat (a plane, a disc or a rectangle): "
                                  "it moves along its face normal");
    const PressureControl& c = m.control;
    if (!(c.pressure > 0) || !std::isfinite(c.pressure)) fail("pressure", c.pressure, "finite and > 0 Pa");
    if (!(c.area >= 0) || !std::isfinite(c.area)) fail("area", c.area, "finite and >= 0 m^2 (0: the shape's own)");
    if (c.area == 0 && !(shape_area > 0))
      fail("area", c.area, "> 0 m^2 for an infinite plane (the cross-section it presses, e.g. the die's)");
    if (!(c.approach_speed > 0) || !std::isfinite(c.approach_speed))
      fail("approach_speed", c.approach_speed, "finite and > 0 m/s (below P A / (K dt), K the bed's stiffness)");
    if (!(c.mass >= 0) || !std::isfinite(c.mass)) fail("mass", c.mass, "finite and >= 0 kg (0: overdamped)");
  }
}

// One step of a punch's dynamics (see the header comment): the new speed ds/dt [m/s] from the old one,
// the target force P A [N], the dashpot c [kg/s], the mass M [kg], the load L [N] and dt [s].
inline double punch_speed(double speed, double target_force, double dashpot, double mass, double load, double dt) {
  return (mass * speed + dt * (target_force - load)) / (mass + dashpot * dt);
}

// A punch whose speed swings back and forth by more than v_0 / 2 every step, 16 steps in a row, is
// unstable: the run stops with the stiffness it meets and the remedies. change: this step's change of
// its speed; load_change: of its load; target_force: P A [N].
inline void check_chatter(int w, const char* name, WallMotionState& m, double change, double load_change, double dt,
                          double approach_speed, double target_force) {
  const bool swings = change * m.speed_change < 0 && std::fabs(change) > 0.5 * approach_speed;
  m.chatter = swings ? m.chatter + 1 : 0;
  m.speed_change = change;
  if (m.chatter < 16) return;
  const double stiffness = std::fabs(load_change / (dt * (m.speed - change)));  // |dL| over the last step's travel
  std::ostringstream s;
  s << "tms::Simulation: the pressure-controlled wall " << w << " (" << name << ") chatters: its speed swings "
    << "back and forth by more than half its approach speed every step (now " << m.speed << " m/s). Its contacts "
    << "are too stiff for its step: it meets K = " << stiffness << " N/m, and a massless punch is stable only while "
    << "K dt approach_speed < 2 P A. Lower approach_speed below " << target_force / (stiffness * dt)
    << " m/s, or give the punch a mass of at least " << 0.25 * stiffness * dt * dt << " kg (tms/walls/motion.hpp).";
  throw InstabilityError(s.str());
}

}  // namespace detail

}  // namespace tms
