// tms/contact/hertz_mindlin.hpp: Hertz-Mindlin with plastic overlap (MODEL.md 3.1; paper eqs 13-16,
// A.2-A.11). This is the reference law and the tutorial for writing a new one:
//
//  1. A nested aggregate `Params` with every constant the law needs, mixed and precomputed on the host
//     (here E*, G*, the damping factor from the restitution coefficient, the friction coefficient);
//     `make()` builds it from material values and checks them.
//  2. A nested trivially copyable `State`: the per-contact history that survives neighbour-list rebuilds
//     (here the plastic overlap delta_pl and the tangential spring).
//  3. `initial_state(params, geometry, at_start)`: a contact present when the simulation starts gets
//     delta_pl = its overlap (eq. 16, the green body starts stress-free); a later one starts at zero.
//  4. `eval(params, geometry, state)`: the force on j for this step (i gets the opposite), in the sign
//     convention of tms/contact/geometry.hpp; it may update the state. No allocation, no exceptions.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"

namespace tms {

struct HertzMindlin {
  struct Params {
    double effective_youngs_modulus = 0;  // E* [Pa] (A.10)
    double effective_shear_modulus = 0;   // G* [Pa] (A.11)
    double damping_factor = 0;            // 2 sqrt(5/6) zeta, zeta = -ln e / sqrt(pi^2 + ln^2 e) (A.3, A.7)
    double friction = 0.5;                // Coulomb mu; < 0 means no limit
    bool clamp_normal_force = false;      // clamp the net normal force at zero (no attraction)
  };

  struct State {
    double plastic_overlap = 0;  // delta_pl [m] (15, 16)
    Vec3 tangential_spring{};    // accumulated tangential displacement of j relative to i [m] (A.5)
  };

  // Damping ratio of eq. A.7 for a restitution coefficient e in (0, 1].
  static double damping_ratio(double restitution) {
    const double l = std::log(restitution);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  }

  // Params for two materials (E [Pa], nu, restitution e, friction mu; mu < 0: no Coulomb limit). An
  // infinite E is a rigid body (a rigid wall: E* = E_i / (1 - nu_i^2), 1/G* = (2 - nu_i) / G_i); not both.
  static Params make(double E_i, double nu_i, double E_j, double nu_j, double restitution, double friction = 0.5) {
    auto check = [](bool ok, const char* name, double v, const char* range) {
      if (!ok)
        throw std::invalid_argument(std::string("tms::HertzMindlin: ") + name + " = " + std::to_string(v) +
                                    " is out of range; allowed: " + range);
    };
    check(E_i > 0, "youngs_modulus", E_i, "> 0 Pa (infinity: a rigid body)");
    check(E_j > 0, "youngs_modulus", E_j, "> 0 Pa (infinity: a rigid body)");
    check(std::isfinite(E_i) || std::isfinite(E_j), "youngs_modulus", E_i, "finite for one of the two bodies");
    check(nu_i > -1 && nu_i < 0.5, "poisson_ratio", nu_i, "(-1, 0.5)");
    check(nu_j > -1 && nu_j < 0.5, "poisson_ratio", nu_j, "(-1, 0.5)");
    check(restitution > 0 && restitution <= 1, "restitution", restitution, "(0, 1]");
    check(std::isfinite(friction), "friction", friction, "finite; < 0 for no limit");
    Params p;
    p.effective_youngs_modulus = effective_youngs_modulus(E_i, nu_i, E_j, nu_j);
    p.effective_shear_modulus = effective_shear_modulus(E_i, nu_i, E_j, nu_j);
    p.damping_factor = 2.0 * std::sqrt(5.0 / 6.0) * damping_ratio(restitution);
    p.friction = friction;
    return p;
  }
  // One material.
  static Params make(double E, double nu, double restitution, double friction = 0.5) {
    return make(E, nu, E, nu, restitution, friction);
  }

  static TMS_HD TMS_INLINE State initial_state(const Params&, const ContactGeometry& g, bool at_start) {
    State s;
    s.plastic_overlap = at_start ? g.overlap : 0.0;
    return s;
  }

  static TMS_HD TMS_INLINE ContactForce eval(const Params& p, const ContactGeometry& g, State& s) {
    ContactForce out;
    const double elastic_overlap = g.overlap - s.plastic_overlap;  // delta_HM (15)
    if (elastic_overlap <= 0.0) {  // unloaded about the flattened shape: no contact force
      s.tangential_spring = Vec3{};
      return out;
    }
    const Vec3& n = g.normal;
    const double root = std::sqrt(g.effective_radius * g.overlap);
    const double normal_stiffness = 2.0 * p.effective_youngs_modulus * root;      // S_n (A.2)
    const double tangential_stiffness = 8.0 * p.effective_shear_modulus * root;   // S_t (A.4)
    const double vn = dot(g.contact_velocity, n);
    const Vec3 vt = g.contact_velocity - vn * n;

    double fn = 2.0 / 3.0 * normal_stiffness * elastic_overlap                    // (13), Hertz form
                - p.damping_factor * std::sqrt(normal_stiffness * g.effective_mass) * vn;  // (A.3)
    if (p.clamp_normal_force && fn < 0.0) fn = 0.0;

    // Tangential spring: keep it in the current tangent plane (rotate, keep its length), then add v_t dt.
    Vec3 xi = s.tangential_spring;
    const double len2 = norm2(xi);
    if (len2 > 0.0) {
      xi = xi - dot(xi, n) * n;
      const double l2 = norm2(xi);
      if (l2 > 0.0) xi *= std::sqrt(len2 / l2);
    }
    xi += g.dt * vt;
    Vec3 ft = -tangential_stiffness * xi
              - p.damping_factor * std::sqrt(tangential_stiffness * g.effective_mass) * vt;  // (14), (A.6)
    if (p.friction >= 0.0) {
      const double limit = p.friction * std::fabs(fn);
      const double ft2 = norm2(ft);
      if (ft2 > limit * limit) {  // sliding: force at the Coulomb limit, spring rescaled to |F_t| / S_t
        ft *= limit / std::sqrt(ft2);
        xi = -(1.0 / tangential_stiffness) * ft;
      }
    }
    s.tangential_spring = xi;
    out.force = fn * n + ft;
    out.tangential = ft;
    return out;
  }
};

// Host-side check of parameters made by hand (make() checks its inputs); throws std::invalid_argument.
inline void validate(const HertzMindlin::Params& p) {
  auto check = [](bool ok, const char* name, double v, const char* range) {
    if (!ok)
      throw std::invalid_argument(std::string("tms::HertzMindlin::Params::") + name + " = " + std::to_string(v) +
                                  " is out of range; allowed: " + range);
  };
  check(p.effective_youngs_modulus > 0 && std::isfinite(p.effective_youngs_modulus), "effective_youngs_modulus",
        p.effective_youngs_modulus, "finite and > 0 Pa");
  check(p.effective_shear_modulus > 0 && std::isfinite(p.effective_shear_modulus), "effective_shear_modulus",
        p.effective_shear_modulus, "finite and > 0 Pa");
  check(p.damping_factor >= 0 && std::isfinite(p.damping_factor), "damping_factor", p.damping_factor, "finite and >= 0");
  check(std::isfinite(p.friction), "friction", p.friction, "finite; < 0 for no Coulomb limit");
}

}  // namespace tms
