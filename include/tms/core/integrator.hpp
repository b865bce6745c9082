// tms/core/integrator.hpp: time integrators (a policy of Simulation).
//
// Leapfrog (semi-implicit Euler; velocities live at half steps): v += dt F / m, then x += dt v, and the
// same for rotation with I = 2/5 m R^2. Stiff viscous contacts (sintering, MODEL.md 3.2) come in as a
// damping tensor C = sum_j c_t I + (c_n - c_t) n n^T and the neighbours' velocities; they are
// integrated implicitly per particle, v' = (m I + dt C)^{-1} (m v + dt (F + sum_j C_ij v_j)), which is
// unconditionally stable for any c and reduces to the explicit kick when C = 0.
// Frozen never moves a particle: the heat-only path over a static packing.
#pragma once

#include "tms/config.hpp"
#include <concepts>

#include "tms/core/vec3.hpp"

namespace tms {

// What the integrator gets for one particle.
struct ParticleUpdate {
  double dt;
  double mass;      // mechanical mass [kg]
  double inertia;   // moment of inertia [kg m^2]
  Vec3 force;       // explicit force [N]
  Vec3 torque;      // [N m]
  Sym3 damping;     // implicit damping tensor sum_j C_ij [kg/s] (zero without stiff laws)
  Vec3 damping_rhs; // sum_j C_ij v_j with the neighbours' current velocities [N]
};

struct Leapfrog {
  static constexpr bool moves_particles = true;

  template <bool Implicit>
  static TMS_HD TMS_INLINE void advance(const ParticleUpdate& u, Vec3& x, Vec3& v, Vec3& w) {
    if constexpr (Implicit) {
      Sym3 a = u.damping;
      a.xx *= u.dt; a.yy *= u.dt; a.zz *= u.dt; a.xy *= u.dt; a.xz *= u.dt; a.yz *= u.dt;
      a.add_diagonal(u.mass);
      v = a.solve(u.mass * v + u.dt * (u.force + u.damping_rhs));
    } else {
      v += (u.dt / u.mass) * u.force;
    }
    w += (u.dt / u.inertia) * u.torque;
    x += u.dt * v;
  }
};

struct Frozen {
  static constexpr bool moves_particles = false;

  template <bool Implicit>
  static TMS_HD TMS_INLINE void advance(const ParticleUpdate&, Vec3&, Vec3&, Vec3&) {}
};

template <class I>
concept Integrator = requires { { I::moves_particles } -> std::convertible_to<bool>; } &&
    requires(const ParticleUpdate& u, Vec3& a) {
      I::template advance<false>(u, a, a, a);
      I::template advance<true>(u, a, a, a);
    };

}  // namespace tms
