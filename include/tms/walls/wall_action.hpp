// tms/walls/wall_action.hpp: what one particle-wall contact leaves for the walls' outputs (its
// action on the wall) and the flag of its slot; also what a checkpoint keeps of such a contact, and
// what a wall reports (WallReport).
#pragma once

#include <cstddef>

#include "tms/core/vec3.hpp"

namespace tms {

// What one (particle, wall) contact did to the wall in the last step: the law's force on it, its
// torque about the wall's reference point and the heat flow into it. With an implicit law (sintering)
// also the dashpot c_n, c_t along n and the contact point's arm from the reference point, so that the
// dashpot's force C (v_i - v_w) with the particle's new velocity is added when the walls' forces are
// reduced.
template <bool Implicit>
struct WallAction {
  Vec3 force;       // [N]
  Vec3 torque;      // [N m]
  double heat = 0;  // [W]
};
template <>
struct WallAction<true> : WallAction<false> {
  Vec3 normal;  // n, from the particle to the wall
  Vec3 arm;     // contact point - reference point [m]
  double normal_damping = 0, tangential_damping = 0;  // c_n, c_t [kg/s]
};

// A slot's flag: the law's state is live (the law acts), or only a heat mechanism acts.
inline constexpr unsigned char wall_live_flag = 1, wall_heat_only_flag = 2;

// A particle-wall contact as the host sees it (Simulation::checkpoint): the wall (its number in the
// WallSet), the particle, the slot's flag, the law's state and the last step's action.
template <class State>
struct WallContactRecord {
  int wall = 0, particle = 0;
  unsigned char flag = 0;
  State state{};
  WallAction<true> action{};
};

// One wall's outputs after a step (SI units): WallSystem::report.
struct WallReport {
  int wall = 0;
  const char* shape = "";
  Vec3 position;         // its reference point now [m] (a plane's point, a disc's centre, ...)
  Vec3 displacement;     // since the start [m]
  Vec3 velocity;         // during the last step [m/s]
  Vec3 force;            // on the wall from the particles [N]
  Vec3 torque;           // on the wall about its reference point [N m]
  double heat_flow = 0;  // into the wall [W] (0 for an adiabatic wall)
  double load = 0;       // flat walls: the compressive load -force . face normal [N]
  double area = 0;       // flat walls: the area the pressure is taken over [m^2] (0: a plane without one)
  double pressure = 0;   // load / area [Pa] (0 without an area)
  double target_pressure = 0;  // a punch's target P [Pa]
  double travel = 0;           // a punch's travel along its face normal, toward the particles [m]
  std::size_t contacts = 0;    // particles the law acts between and the wall
};

}  // namespace tms
