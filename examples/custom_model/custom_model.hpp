// custom_model.hpp: a model of one's own, written outside the library (docs/extending.md is the
// tutorial that walks through this file). Three parts, each a plain struct that tms composes:
//
//   CapillaryBridge<Elastic>  a contact law: any elastic law of tms (Hertz-Mindlin by default) plus a
//                             liquid bridge that pulls across a gap until it ruptures, and a rolling
//                             resistance that is a couple of its own
//   VolumetricHeating         a heat mechanism: a heat source in every particle's volume (microwave or
//                             induction heating of the powder)
//
// and tms's own parts do the rest (neighbour search reaching as far as the bridge, conduction through
// the contacts, the integrator, the schedules, both backends).
#pragma once

#include <cmath>
#include <numbers>

#include <tms/tms.hpp>

namespace custom {

// The capillary bridge of a wetting liquid between two spheres, after Fisher (1926): at contact it pulls
// with F0 = 2 pi R* gamma cos(theta); it ruptures at the gap s_r = (1 + theta/2) V^(1/3) of Lian,
// Thornton & Adams (1993), V the liquid volume of the bridge. Between, this example lets the pull fall
// linearly to zero at s_r (a stand-in: Willett et al. (2000) give measured shapes). The rolling
// resistance is a viscous couple on the relative rolling spin, capped at mu_r R* |F_n| (a bridge's
// meniscus, or the contact's own asperities, resist rolling).
template <class Elastic = tms::HertzMindlin>
struct CapillaryBridge {
  // The law reads the two spins besides the geometry (tms::ContactGeometryWith, tms/contact/geometry.hpp).
  using pair_fields = tms::FieldList<tms::field::AngularVelocity>;
  using Geometry = tms::ContactGeometryWith<tms::field::AngularVelocity>;

  struct Params {
    typename Elastic::Params elastic{};
    double surface_tension = 0.072;   // gamma [N/m] (water)
    double contact_angle = 0.0;       // theta [rad]
    double bridge_volume = 0;         // V [m^3]
    double rolling_viscosity = 0;     // eta_r [N m s]: M = -eta_r (w_j - w_i)_perp
    double rolling_friction = 0.05;   // mu_r [-]: |M| <= mu_r R* |F_n|
  };
  struct State {
    typename Elastic::State elastic{};
  };

  // tms lists and evaluates every pair closer than the rupture distance (tms/concepts.hpp).
  static double interaction_range(const Params& p) {
    return (1.0 + 0.5 * p.contact_angle) * std::cbrt(p.bridge_volume);
  }

  static TMS_HD State initial_state(const Params& p, const Geometry& g, bool at_start) {
    return {Elastic::initial_state(p.elastic, g, at_start && g.overlap > 0)};  // a green contact only where it touches
  }

  static TMS_HD tms::ContactForceCouple eval(const Params& p, const Geometry& g, State& s) {
    tms::ContactForceCouple f;
    if (g.overlap > 0) static_cast<tms::ContactForce&>(f) = Elastic::eval(p.elastic, g, s.elastic);
    // The bridge: F0 at contact and beyond, falling to 0 at the rupture gap (attraction: toward i).
    const double pull0 = 2.0 * std::numbers::pi * g.effective_radius * p.surface_tension * std::cos(p.contact_angle);
    const double rupture = (1.0 + 0.5 * p.contact_angle) * std::cbrt(p.bridge_volume), gap = -g.overlap;
    const double pull = gap <= 0 ? pull0 : (gap < rupture ? pull0 * (1.0 - gap / rupture) : 0.0);
    f.force -= pull * g.normal;
    // Rolling resistance: a couple on j (i gets the opposite), so the pair's angular momentum stays.
    const tms::Vec3 spin = g.field_j<tms::field::AngularVelocity>() - g.field_i<tms::field::AngularVelocity>();
    const tms::Vec3 rolling = spin - tms::dot(spin, g.normal) * g.normal;
    tms::Vec3 couple = -p.rolling_viscosity * rolling;
    const double cap = p.rolling_friction * g.effective_radius * std::fabs(tms::dot(f.force, g.normal));
    const double size = tms::norm(couple);
    if (size > cap) couple *= cap / size;
    f.couple = couple;
    return f;
  }
};

// A volumetric heat source q''' [W/m^3] in every particle: Q = q''' 4/3 pi R^3 (a particle mechanism:
// it sees one particle's radius, temperature and flags, tms::SurfaceContext).
struct VolumetricHeating {
  struct Params {
    double power_density = 0;  // q''' [W/m^3]
  };
  static TMS_HD double heat(const Params& p, const tms::SurfaceContext& c) {
    return p.power_density * 4.0 / 3.0 * 3.14159265358979323846 * c.radius * c.radius * c.radius;
  }
};

}  // namespace custom
