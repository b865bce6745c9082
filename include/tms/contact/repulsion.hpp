// tms/contact/repulsion.hpp: the repulsion that stops over-densification (MODEL.md 3.3; paper eqs.
// 17-18): a Hertz force about the largest overlap delta_max,
//
//   delta_rep = delta - delta_max                                           (18)
//   F_n = 2/3 S_n delta_rep - d sqrt(S_n m*) v_n   for delta > delta_max   (17, damping as A.3)
//   S_n = 2 E* sqrt(R* delta)   (whole overlap, as Hertz-Mindlin: MODEL.md 3.1 and 3.3)
//
// delta_max comes from the stop criterion r_c/R <= 0.8 (paper section 2.3): r_c^2 = 4 R* delta and
// R = 2 R* give delta_max = (0.8 R)^2 / (4 R*) = 0.8^2 R*, i.e. 0.32 R for equal spheres.
// Translational relative velocity, no torque, no tangential force (MODEL.md 2, 3.3). TmsContact adds
// this on top of the sintering force, so the pair settles where the two balance.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"
#include "tms/contact/hertz_mindlin.hpp"

namespace tms {

struct HertzRepulsion {
  struct Params {
    double effective_youngs_modulus = 0;  // E* [Pa] (A.10)
    double damping_factor = 0;            // 2 sqrt(5/6) zeta from the restitution coefficient (A.3, A.7)
    double max_neck_ratio = 0.8;          // stop criterion max r_c/R (paper Table 1; MUSEN today: 0.746)
    // true: S_n from the whole overlap (MODEL.md 3.3, MUSEN). false: from delta_rep, i.e. the plain Hertz
    // law 4/3 E* sqrt(R*) delta_rep^(3/2) about delta_max (much softer: the pair settles ~10x deeper).
    bool stiffness_from_whole_overlap = true;
  };

  // Same elastic constants as the Hertz-Mindlin law of the pair.
  static Params make(const HertzMindlin::Params& elastic, double max_neck_ratio = 0.8) {
    Params p;
    p.effective_youngs_modulus = elastic.effective_youngs_modulus;
    p.damping_factor = elastic.damping_factor;
    p.max_neck_ratio = max_neck_ratio;
    return p;
  }

  // delta_max = (ratio R)^2 / (4 R*) with R = 2 R* [m].
  static TMS_HD TMS_INLINE double max_overlap(const Params& p, const ContactGeometry& g) {
    return p.max_neck_ratio * p.max_neck_ratio * g.effective_radius;
  }
  // The overlap beyond which this law acts (what a regime selector compares with).
  static TMS_HD TMS_INLINE double onset_overlap(const Params& p, const ContactGeometry& g) { return max_overlap(p, g); }

  // Force on j; zero for delta <= delta_max.
  static TMS_HD TMS_INLINE ContactForce eval(const Params& p, const ContactGeometry& g) {
    ContactForce out;
    const double excess = g.overlap - max_overlap(p, g);  // delta_rep (18)
    if (!(excess > 0.0)) return out;
    const double stiffness_overlap = p.stiffness_from_whole_overlap ? g.overlap : excess;
    const double stiffness = 2.0 * p.effective_youngs_modulus * std::sqrt(g.effective_radius * stiffness_overlap);
    const double vn = dot(g.relative_velocity, g.normal);
    const double fn = 2.0 / 3.0 * stiffness * excess - p.damping_factor * std::sqrt(stiffness * g.effective_mass) * vn;
    out.force = fn * g.normal;
    return out;
  }

  // The ContactLaw form (repulsion only, at every temperature).
  struct State {};
  static TMS_HD TMS_INLINE State initial_state(const Params&, const ContactGeometry&, bool) { return {}; }
  static TMS_HD TMS_INLINE ContactForce eval(const Params& p, const ContactGeometry& g, State&) { return eval(p, g); }
};

inline void validate(const HertzRepulsion::Params& p) {
  auto check = [](bool ok, const char* name, double v, const char* range) {
    if (!ok)
      throw std::invalid_argument(std::string("tms::HertzRepulsion::Params::") + name + " = " + std::to_string(v) +
                                  " is out of range; allowed: " + range);
  };
  check(p.effective_youngs_modulus > 0 && std::isfinite(p.effective_youngs_modulus), "effective_youngs_modulus",
        p.effective_youngs_modulus, "finite and > 0 Pa");
  check(p.damping_factor >= 0 && std::isfinite(p.damping_factor), "damping_factor", p.damping_factor,
        "finite and >= 0");
  check(p.max_neck_ratio > 0 && p.max_neck_ratio < 2, "max_neck_ratio", p.max_neck_ratio,
        "0 < r_c/R < 2 (paper: 0.8)");
}

}  // namespace tms
