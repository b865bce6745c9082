// tms/core/diagnostics.hpp: whole-system quantities of a particle view, reduced on its backend
// (deterministic sums): kinetic energy, linear and angular momentum with the mechanical masses, and the
// heat content. Simulation's members of the same names call these.
#pragma once

#include <cstddef>

#include "tms/concepts.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// Kinetic energy, translation plus rotation (I = 2/5 m R^2) [J].
template <class B, class View>
double kinetic_energy(const B& backend, const View& p) {
  return reduce_sum(backend, p.size, TMS_LAMBDA(std::size_t i) {
    const double I = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
    return 0.5 * p.mass[i] * norm2(p.velocity[i]) + 0.5 * I * norm2(p.angular_velocity[i]);
  });
}

template <class B, class View>
Vec3 linear_momentum(const B& backend, const View& p) {
  return {reduce_sum(backend, p.size, TMS_LAMBDA(std::size_t i) { return p.mass[i] * p.velocity[i].x; }),
          reduce_sum(backend, p.size, TMS_LAMBDA(std::size_t i) { return p.mass[i] * p.velocity[i].y; }),
          reduce_sum(backend, p.size, TMS_LAMBDA(std::size_t i) { return p.mass[i] * p.velocity[i].z; })};
}

// Component c (0, 1, 2) of the angular momentum about the origin, sum m x cross v + I w.
template <class B, class View>
double angular_momentum_component(const B& backend, const View& p, int c) {
  return reduce_sum(backend, p.size, TMS_LAMBDA(std::size_t i) {
    const Vec3 l = p.mass[i] * cross(p.position[i], p.velocity[i]) +
                   (0.4 * p.mass[i] * p.radius[i] * p.radius[i]) * p.angular_velocity[i];
    return c == 0 ? l.x : (c == 1 ? l.y : l.z);
  });
}
template <class B, class View>
Vec3 angular_momentum(const B& backend, const View& p) {
  return {angular_momentum_component(backend, p, 0), angular_momentum_component(backend, p, 1),
          angular_momentum_component(backend, p, 2)};
}

// Sum of m_i c_p(T_i) T_i [J] (the heat content for a constant c_p), with Physics's heat model.
template <class Physics, class B, class View>
double total_heat_content(const B& backend, const View& p, const typename Physics::Constants& c) {
  return reduce_sum(backend, p.size, TMS_LAMBDA(std::size_t i) {
    return Physics::heat_capacity(c, p, static_cast<int>(i)) * p.temperature[i];
  });
}

}  // namespace tms
