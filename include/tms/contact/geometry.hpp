// tms/contact/geometry.hpp: what a contact law sees of a pair, and what it returns.
//
// Sign convention (MODEL.md section 2), the same for every law:
//   n points from i to j; v_rel is the velocity of j relative to i; v_n = v_rel . n (< 0 while the
//   spheres approach); a normal force is the force on j along n, positive = repulsive; i receives the
//   opposite of every force returned.
#pragma once

#include <cmath>

#include "tms/config.hpp"
#include "tms/core/detail/param_pack.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// Everything the loop over pairs knows about one candidate pair (i < j) at the current step.
// Filled by the pair loop; laws read what they need. All SI.
struct ContactGeometry {
  Vec3 normal;                  // n, unit vector from i to j
  double distance = 0;          // |x_j - x_i| [m]
  double overlap = 0;           // delta = R_i + R_j - distance [m] (eq. A.1); > 0 in contact
  double radius_i = 0, radius_j = 0;  // R_i, R_j [m]
  double effective_radius = 0;  // R* = R_i R_j / (R_i + R_j) [m] (A.9)
  double effective_mass = 0;    // m* from the mechanical masses [kg] (A.8)
  Vec3 relative_velocity;       // v_j - v_i, translational [m/s]
  Vec3 contact_velocity;        // v_j - v_i + w_j x (-a_j n) - w_i x (a_i n), a = R - delta/2 [m/s]
  double temperature_i = 0, temperature_j = 0;  // [K]
  double conductivity_i = 0, conductivity_j = 0;  // kappa(T_i), kappa(T_j) [W/(m K)]
  double dt = 0;                // time step [s]

  // "Particle radius" R of the sintering and conduction laws: 2 R* (= R for equal spheres).
  TMS_HD TMS_INLINE double pair_radius() const { return 2.0 * effective_radius; }
  // Neck radius r_c = sqrt(4 R* delta) (eq. 7 generalised), 0 when not in contact.
  TMS_HD TMS_INLINE double neck_radius() const {
    return overlap > 0 ? std::sqrt(4.0 * effective_radius * overlap) : 0.0;
  }
  // r_c^2 = 4 R* delta (no square root), 0 when not in contact.
  TMS_HD TMS_INLINE double neck_radius_squared() const { return overlap > 0 ? 4.0 * effective_radius * overlap : 0.0; }
  // Contact temperature T_bar = (T_i + T_j) / 2 (eq. 20) [K].
  TMS_HD TMS_INLINE double mean_temperature() const { return 0.5 * (temperature_i + temperature_j); }
  // Normal and tangential parts of a relative velocity.
  TMS_HD TMS_INLINE double normal_speed(const Vec3& v) const { return dot(v, normal); }
  TMS_HD TMS_INLINE Vec3 tangential_part(const Vec3& v) const { return v - dot(v, normal) * normal; }
};

// The geometry of a law that reads more per-particle fields (tms/core/fields.hpp): a user field, or a
// core field the geometry does not carry (the spins tms::field::AngularVelocity, for rolling and
// twisting resistance). The law declares `using pair_fields = tms::FieldList<GrainSize>;` and its eval
// takes a ContactGeometryWith<GrainSize>, whose field_i<GrainSize>() and field_j<GrainSize>() are the
// two particles' values (loaded only for such laws, so that no other law pays for them).
template <class F>
struct PairFieldValues {
  typename F::value_type i{}, j{};
};
template <class... F>
struct ContactGeometryWith : ContactGeometry {
  detail::ParamPack<PairFieldValues<F>...> fields{};
  template <class X>
  TMS_HD TMS_INLINE const typename X::value_type& field_i() const {
    return detail::pack_get<detail::index_of<X, F...>()>(fields).i;
  }
  template <class X>
  TMS_HD TMS_INLINE const typename X::value_type& field_j() const {
    return detail::pack_get<detail::index_of<X, F...>()>(fields).j;
  }
  template <class X>
  TMS_HD TMS_INLINE PairFieldValues<X>& values() {
    return detail::pack_get<detail::index_of<X, F...>()>(fields);
  }
};

// The geometry type a law's eval takes: ContactGeometryWith<its pair_fields...>, or ContactGeometry.
template <class List>
struct geometry_with_fields;
template <template <class...> class List, class... F>
struct geometry_with_fields<List<F...>> {
  using type = ContactGeometryWith<F...>;
};
template <class L>
struct geometry_of {
  using type = ContactGeometry;
};
template <class L>
  requires requires { typename L::pair_fields; }
struct geometry_of<L> {
  using type = typename geometry_with_fields<typename L::pair_fields>::type;
};
template <class L>
using geometry_of_t = typename geometry_of<L>::type;

// What a contact law returns for one pair.
//  * force: total explicit force on j [N]; i receives -force.
//  * tangential: the part of `force` that acts at the contact point and so exerts torques
//    (torque on i = (a_i n) x (-tangential), on j = (-a_j n) x tangential, with the arms a = R - delta/2
//    to the contact point, so that angular momentum is conserved exactly). Zero for laws without torque.
//  * normal_damping, tangential_damping: viscous coefficients c_n, c_t [kg/s] of a dashpot on the
//    *translational* relative velocity that the integrator applies implicitly (stiff sintering
//    viscosity, MODEL.md 3.2). Such a force is NOT included in `force`. Laws whose damping is not stiff
//    (Hertz-Mindlin) put their damping into `force` and leave these at zero.
struct ContactForce {
  Vec3 force;
  Vec3 tangential;
  double normal_damping = 0;
  double tangential_damping = 0;
};

// What a law returns that also exerts a couple of its own (rolling or twisting resistance):
//  * couple: torque on j [N m]; i receives the opposite. A pure couple, so the pair's angular
//    momentum is conserved whatever it is. It adds to the torques of `tangential`.
// A law whose eval returns this type gets its couple applied; the core carries no couple for the
// others (no cost where no law has one).
struct ContactForceCouple : ContactForce {
  Vec3 couple;
};

// Effective (mixed) material constants, computed on the host.
// E* (A.10): 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
inline double effective_youngs_modulus(double E_i, double nu_i, double E_j, double nu_j) {
  return 1.0 / ((1.0 - nu_i * nu_i) / E_i + (1.0 - nu_j * nu_j) / E_j);
}
// G* (A.11, Mindlin): 1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j, with G = E / (2 (1 + nu)).
inline double effective_shear_modulus(double E_i, double nu_i, double E_j, double nu_j) {
  const double G_i = E_i / (2.0 * (1.0 + nu_i)), G_j = E_j / (2.0 * (1.0 + nu_j));
  return 1.0 / ((2.0 - nu_i) / G_i + (2.0 - nu_j) / G_j);
}

}  // namespace tms
