// tms/core/step_physics.hpp: the physics of one step for one pair and one particle, written once and
// called by every step schedule (tms/schedule/): the pair's geometry, its contact law, its heat
// mechanisms and what it does to each particle (evaluate_pair, add_pair), then the surface heat and the
// integration of one particle (finish_particle). A schedule decides only how these are laid out over
// the pairs and particles (and so what is stored between them); the arithmetic is this file's, which
// is why every schedule gives the same results.
//
// Sign convention (tms/contact/geometry.hpp): n from i to j; a law's force acts on j, i gets the
// opposite; heat flows into i, j gets the opposite. Each particle sums its pairs in a fixed order (its
// row of the half list, then its transposed row), so runs are bit-identical for any thread count.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"
#include "tms/core/detail/two_lanes.hpp"
#include "tms/core/integrator.hpp"
#include "tms/core/materials.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/thermal/heat_integration.hpp"
#include "tms/thermal/heat_model.hpp"
#include "tms/walls/wall_contact.hpp"

namespace tms {

namespace detail {
// What one touching pair does to its particles, in the part every pair has (the gather schedule stores
// it per pair: 64 B, one cache line, or 88 B with a couple).
template <bool Couple>
struct PairActionCommon {
  Vec3 force;               // on j [N] (i gets the opposite)
  Vec3 torque_direction;    // n x F_t [N]: each particle's torque is -(R - delta/2) times this
  double half_overlap = 0;  // delta / 2 [m]
  double heat = 0;          // heat flow into i [W]; its conductance G_ij [W/K] when heat is sub-stepped
};
template <>
struct PairActionCommon<true> : PairActionCommon<false> {
  Vec3 couple;  // the law's own torque on j [N m] (i gets the opposite)
};
}  // namespace detail

template <class Law, class Heat, class Integ = Leapfrog, class Materials = SingleMaterial,
          class HeatIntegrator = HeatInPairPass, class Walls = NoWalls>
struct StepPhysics {
  using law_type = Law;
  using heat_type = Heat;
  using integrator_type = Integ;
  using materials_type = Materials;
  using heat_integration_type = HeatIntegrator;
  using walls_type = Walls;  // tms/walls/: NoWalls compiles none of it
  using state_type = typename Law::State;
  using law_params = typename Law::Params;
  using force_type = contact_force_t<Law>;
  using geometry_type = geometry_of_t<Law>;  // ContactGeometry, or ContactGeometryWith<the law's pair_fields>

  static constexpr bool implicit = has_implicit_damping<Law>();
  static constexpr bool couples = has_couple_v<force_type>;
  static constexpr bool law_gapped = HasInteractionRange<Law>;
  static constexpr bool heat_gapped = Heat::has_gapped_pair_mechanisms;
  static constexpr bool gapped = law_gapped || heat_gapped;
  static constexpr int materials = Materials::count;
  static constexpr bool reads_material = materials > 1 || Heat::per_material;
  // The explicit heat update has a stability limit wherever some mechanism exchanges heat.
  static constexpr bool heat_checked = Heat::enabled && (Heat::has_pair_mechanisms || Heat::has_particle_mechanisms);
  static constexpr bool has_walls = Walls::enabled;
  // The temperatures are updated in the step's pass (HeatInPairPass), or afterwards on their own clock
  // (HeatSubsteps): then the pass stores each pair's conductance G_ij, in the action's `heat`, instead.
  static constexpr bool heat_in_pass = HeatIntegrator::in_pair_pass;
  static constexpr bool updates_temperature_in_pass = Heat::enabled && heat_in_pass;
  static constexpr bool stores_conductance = Heat::enabled && !heat_in_pass && Heat::has_pair_mechanisms;
  using pair_parameters = PairParameters<law_params, materials>;

  // What every kernel of one step reads besides the particles, the list and the contact states (and,
  // with walls, the walls and their contacts' slots: the base's member `walls`, tms/walls/wall_contact.hpp).
  struct Constants : WallConstantsBase<Walls, state_type, implicit> {
    pair_parameters law;                 // the law's parameters (per pair of materials)
    typename Heat::Params heat;
    double dt = 0;                       // [s]
    Vec3 gravity;                        // [m/s^2]
    double environment_temperature = 0;  // T_env [K]
    double law_range = 0;                // the law's interaction range [m] (gapped laws only)
    double heat_range = 0;               // the pair heat mechanisms' largest range [m] (gapped only)
    TMS_HD TMS_INLINE double reach() const { return law_range > heat_range ? law_range : heat_range; }
  };

  // A contact's flag (Simulation::contact_active): the law's state is live (its contact exists), with
  // an implicit dashpot this step (the gather schedule's record), or the pair exchanges only heat.
  static constexpr unsigned char live_flag = 1, damped_flag = 2, heat_only_flag = 4;
  static TMS_HD TMS_INLINE bool is_live(unsigned char flag) {
    if constexpr (heat_gapped) return (flag & (live_flag | damped_flag)) != 0;
    else return flag != 0;
  }

  using PairActionExplicit = detail::PairActionCommon<couples>;
  struct PairActionImplicit : PairActionExplicit {
    double normal_damping = 0, tangential_damping = 0;  // implicit dashpot c_n, c_t [kg/s]
    Vec3 normal;                                         // n, from i to j
  };
  using PairAction = std::conditional_t<implicit, PairActionImplicit, PairActionExplicit>;
  // The implicit dashpot of a damped pair, its tensor C_ij = c_t I + (c_n - c_t) n n^T (dashpot_of),
  // stored apart from the common record (48 B, written only by sintering pairs) in the gather schedule:
  // formed once per pair there, where each of its two particles would form it again.
  using PairDashpot = Sym3;
  // pair_overlap's results: what a staged pair pass keeps between its stages.
  struct PairOverlap {
    Vec3 normal;
    double distance, radius_i, radius_j, overlap;
  };
  // A particle's sums over its pairs.
  struct ParticleSums {
    Vec3 force, torque;
    double heat = 0;   // [W]
    Sym3 damping{};    // sum_j C_ij [kg/s]
    Vec3 damping_rhs;  // sum_j C_ij v_j [N]
  };
  // A particle's state after the step.
  struct ParticleNext {
    Vec3 x, v, w;
    double T, kappa;
  };

  // ---- per pair -------------------------------------------------------------------------------
  // The pair's law parameters, and a particle's material id (0, and not read, with one material).
  template <class View>
  static TMS_HD TMS_INLINE const law_params& pair_law(const Constants& c, const View& p, int i, int j) {
    if constexpr (materials == 1) return (void)p, (void)i, (void)j, c.law.only;
    else return c.law(p.material[i], p.material[j]);
  }
  template <class View>
  static TMS_HD TMS_INLINE int material_of(const View& p, int i) {
    if constexpr (reads_material) return p.material[i];
    else return (void)p, (void)i, 0;
  }

  // Geometry of pair (i, j), in two parts: pair_overlap (positions and radii: all that an open pair
  // needs) and complete_geometry (the rest), so that the pair passes read no velocity, spin, mass or
  // temperature of a listed pair that does not act. These read only; they take any view so that a
  // kernel's writing view is read in place.
  //
  // SkipOpen: a pair that certainly does not act gets only its radii and overlap = -infinity, without
  // the square root and the division (a third to a half of the listed pairs lie in the skin; on the
  // GPU these are long dependent chains); distance and normal are not filled, and no caller reads them
  // (nor the value of the overlap) for such a pair. Every other pair gets the same bits as without
  // SkipOpen. The test d2 > s^2 (1 + 1e-12), with s = R_i + R_j (+ the reach of gapped laws) as
  // computed below and d2 = |d|^2 as the square root reads it, is conservative: the computed
  // fl(fl(s s) c), c = fl(1 + 1e-12), is at least s^2 (1 - u)^2 c > s^2 (u = 2^-53, the unit
  // roundoff; s^2 lies far above the subnormals for any radius), so d2 > s^2, hence sqrt(d2) > s and,
  // rounding being monotone and s a double, the correctly rounded fl(sqrt(d2)) >= s: the overlap
  // fl(R_i + R_j - distance) is <= -reach as well. A NaN d2 fails the test and takes the full path.
  template <bool SkipOpen = false, class View>
  static TMS_HD TMS_INLINE void pair_overlap(const View& p, int i, int j, ContactGeometry& g, double reach = 0.0) {
    const Vec3 d = p.position[j] - p.position[i];
    g.radius_i = p.radius[i];
    g.radius_j = p.radius[j];
    const double d2 = norm2(d), s = g.radius_i + g.radius_j;
    if constexpr (SkipOpen) {
      if constexpr (gapped) {
        const double t = s + reach;
        if (d2 > t * t * (1.0 + 1e-12)) {
          g.overlap = -HUGE_VAL;
          return;
        }
      } else {
        (void)reach;
        if (d2 > s * s * (1.0 + 1e-12)) {
          g.overlap = -HUGE_VAL;
          return;
        }
      }
    } else {
      (void)reach;
    }
    g.distance = std::sqrt(d2);
    g.normal = g.distance > 0 ? (1.0 / g.distance) * d : Vec3{0, 0, 1};
    g.overlap = s - g.distance;
  }
  // pair_overlap (in full: no SkipOpen) of the listed pairs k0 .. k0 + m - 1 into out[0 .. m): on host
  // cores two pairs at a time in the lanes of one register (tms/core/detail/two_lanes.hpp: the same IEEE
  // operations in the same order, so the same bits as pair_overlap; tests/cases/test_core_schedule.hpp
  // compares them), elsewhere one by one.
  template <class View>
  static TMS_HD TMS_INLINE void pair_overlaps(const View& p, const int* first, const int* second, std::size_t k0,
                                              std::size_t m, PairOverlap* out) {
    std::size_t q = 0;
#if TMS_TWO_LANES
    using detail::TwoLanes;
    for (; q + 1 < m; q += 2) {
      const int i0 = first[k0 + q], j0 = second[k0 + q], i1 = first[k0 + q + 1], j1 = second[k0 + q + 1];
      const Vec3 xi0 = p.position[i0], xj0 = p.position[j0], xi1 = p.position[i1], xj1 = p.position[j1];
      const TwoLanes dx = TwoLanes::of(xj0.x, xj1.x) - TwoLanes::of(xi0.x, xi1.x);  // d = x_j - x_i
      const TwoLanes dy = TwoLanes::of(xj0.y, xj1.y) - TwoLanes::of(xi0.y, xi1.y);
      const TwoLanes dz = TwoLanes::of(xj0.z, xj1.z) - TwoLanes::of(xi0.z, xi1.z);
      const TwoLanes ri = TwoLanes::of(p.radius[i0], p.radius[i1]), rj = TwoLanes::of(p.radius[j0], p.radius[j1]);
      const TwoLanes d2 = dx * dx + dy * dy + dz * dz, s = ri + rj;  // norm2(d), R_i + R_j
      const TwoLanes distance = sqrt(d2);
      const TwoLanes inverse = TwoLanes::both(1.0) / distance, zero = TwoLanes::both(0.0);
      const TwoLanes nx = select_greater(distance, zero, inverse * dx, zero);  // distance > 0 ? d / distance
      const TwoLanes ny = select_greater(distance, zero, inverse * dy, zero);  // : (0, 0, 1)
      const TwoLanes nz = select_greater(distance, zero, inverse * dz, TwoLanes::both(1.0));
      const TwoLanes overlap = s - distance;
      PairOverlap &a = out[q], &b = out[q + 1];
      nx.store(&a.normal.x, &b.normal.x), ny.store(&a.normal.y, &b.normal.y), nz.store(&a.normal.z, &b.normal.z);
      distance.store(&a.distance, &b.distance), overlap.store(&a.overlap, &b.overlap);
      ri.store(&a.radius_i, &b.radius_i), rj.store(&a.radius_j, &b.radius_j);
    }
#endif
    for (; q < m; ++q) {
      ContactGeometry g;
      pair_overlap(p, first[k0 + q], second[k0 + q], g);
      out[q] = {g.normal, g.distance, g.radius_i, g.radius_j, g.overlap};
    }
  }
  template <class View, class G>
  static TMS_HD TMS_INLINE void complete_geometry(const View& p, int i, int j, double dt, G& g) {
    g.effective_radius = g.radius_i * g.radius_j / (g.radius_i + g.radius_j);
    const double m_i = p.mass[i], m_j = p.mass[j];
    g.effective_mass = m_i * m_j / (m_i + m_j);
    g.relative_velocity = p.velocity[j] - p.velocity[i];
    // Lever arms to the contact point, R - delta/2 (their sum is the distance, so torques conserve
    // angular momentum exactly; MODEL.md 2 writes R_i, R_j, which differs by O(delta/R)).
    const double half = 0.5 * g.overlap;
    g.contact_velocity = g.relative_velocity + cross(p.angular_velocity[j], -(g.radius_j - half) * g.normal) -
                         cross(p.angular_velocity[i], (g.radius_i - half) * g.normal);
    g.temperature_i = p.temperature[i];
    g.temperature_j = p.temperature[j];
    g.conductivity_i = p.conductivity[i];
    g.conductivity_j = p.conductivity[j];
    g.dt = dt;
    if constexpr (!std::is_same_v<G, ContactGeometry>) load_pair_fields(p, i, j, g);
  }
  template <class View, class G>
  static TMS_HD TMS_INLINE void make_geometry(const View& p, int i, int j, double dt, G& g) {
    pair_overlap(p, i, j, g);
    complete_geometry(p, i, j, dt, g);
  }

  // The pair's state when the simulation starts (at_start: the green body's contacts); false (and a
  // default state) for a pair on which the law does not act.
  template <class View>
  static TMS_HD TMS_INLINE bool start_contact(const Constants& c, const View& p, int i, int j, state_type& s) {
    geometry_type g;
    make_geometry(p, i, j, c.dt, g);
    if (g.overlap > -law_range_of(c)) {
      s = Law::initial_state(pair_law(c, p, i, j), g, true);
      return true;
    }
    s = state_type{};
    return false;
  }

  // Evaluates listed pair (i, j) with its state s (active: s holds a live contact's history). Returns
  // the pair's flag: 0 when nothing acts (s and a are left alone), live_flag when the law acts (s is
  // its new state), heat_only_flag when only a gapped heat mechanism does.
  template <class View>
  static TMS_HD TMS_INLINE unsigned char evaluate_pair(const Constants& c, const View& p, int i, int j, bool active,
                                                       state_type& s, PairAction& a) {
    geometry_type g;
    if constexpr (gapped) pair_overlap</*SkipOpen=*/true>(p, i, j, g, c.reach());
    else pair_overlap</*SkipOpen=*/true>(p, i, j, g);
    return evaluate_overlapping(c, p, i, j, active, s, a, g);
  }
  // Whether a listed pair whose overlap is this may act (its law, or a pair heat mechanism); where not,
  // evaluate_overlapping returns 0 and writes nothing (the same tests as there).
  static TMS_HD TMS_INLINE bool may_act(const Constants& c, double overlap) {
    if constexpr (!gapped) return (void)c, overlap > 0;
    else return overlap > -law_range_of(c) || (Heat::has_pair_mechanisms && overlap > -heat_range_of(c));
  }
  // The same with g's overlap part (pair_overlap, open pairs skipped or not) already filled in.
  template <class View>
  static TMS_HD TMS_INLINE unsigned char evaluate_overlapping(const Constants& c, const View& p, int i, int j,
                                                              bool active, state_type& s, PairAction& a,
                                                              geometry_type& g) {
    if constexpr (!gapped) {
      if (!(g.overlap > 0)) return 0;
      complete_geometry(p, i, j, c.dt, g);
      const law_params& law = pair_law(c, p, i, j);
      if (!active) s = Law::initial_state(law, g, false);
      const force_type f = Law::eval(law, g, s);
      set_force(a, f, g);
      if constexpr (Heat::has_pair_mechanisms) a.heat = pair_heat_or_conductance(c, g);
      set_damping(a, f, g);
      return live_flag;
    } else {
      const bool law_acts = g.overlap > -law_range_of(c);
      const bool heat_acts = Heat::has_pair_mechanisms && g.overlap > -heat_range_of(c);
      if (!law_acts && !heat_acts) return 0;
      complete_geometry(p, i, j, c.dt, g);
      if (law_acts) {
        const law_params& law = pair_law(c, p, i, j);
        if (!active) s = Law::initial_state(law, g, false);
        const force_type f = Law::eval(law, g, s);
        set_force(a, f, g);
        set_damping(a, f, g);
      }
      if constexpr (Heat::has_pair_mechanisms) a.heat = heat_acts ? pair_heat_or_conductance(c, g) : 0.0;
      return law_acts ? live_flag : heat_only_flag;
    }
  }

  // Adds pair action a to particle `self` of radius R (is_first: self is the pair's i); `other` is the
  // pair's other particle, whose velocity the implicit dashpot reads.
  template <class VelocityPointer>
  static TMS_HD TMS_INLINE void add_pair(ParticleSums& sum, bool is_first, double R, const PairAction& a,
                                         const VelocityPointer& velocity, int other) {
    add_pair_common(sum, is_first, R, a);
    if constexpr (implicit) {
      if (a.normal_damping != 0.0 || a.tangential_damping != 0.0)  // elastic and open pairs add nothing
        add_dashpot(sum, dashpot_of(a), velocity, other);
    } else {
      (void)velocity, (void)other;
    }
  }
  // add_pair in its parts: what every touching pair adds (force, torque, couple, heat), and a damped
  // pair's dashpot C_ij (its tensor, and C_ij v_other). Each goes to its own sums, so the parts may be
  // added in either order within a pair.
  static TMS_HD TMS_INLINE void add_pair_common(ParticleSums& sum, bool is_first, double R, const PairActionExplicit& a) {
    if (is_first) sum.force -= a.force;
    else sum.force += a.force;
    sum.torque -= (R - a.half_overlap) * a.torque_direction;  // (a_i n) x (-F_t) and (-a_j n) x F_t
    if constexpr (couples) {
      if (is_first) sum.torque -= a.couple;
      else sum.torque += a.couple;
    }
    if constexpr (Heat::has_pair_mechanisms && heat_in_pass) {
      if (is_first) sum.heat += a.heat;
      else sum.heat -= a.heat;
    }
  }
  template <class VelocityPointer>
  static TMS_HD TMS_INLINE void add_dashpot(ParticleSums& sum, const Sym3& d, const VelocityPointer& velocity, int other) {
    sum.damping += d;
    sum.damping_rhs += d * static_cast<Vec3>(velocity[other]);
  }
  static TMS_HD TMS_INLINE Sym3 dashpot_of(const PairActionImplicit& a) {
    return Sym3::dashpot(a.normal, a.normal_damping, a.tangential_damping);
  }

#if TMS_TWO_LANES
  // ParticleSums with each vector's x and y, and the damping tensor's components two by two in their order
  // (xx yy | zz xy | xz yz), in the lanes of one register: the host gather's accumulators. add_pair_common
  // and add_dashpot below give each lane the same operations in the same order as ParticleSums' component
  // above, so pack, the additions, unpack give ParticleSums' bits (tests/cases/test_core_schedule.hpp).
  struct PackedSums {
    detail::TwoLanes force_xy, torque_xy, damping_xx_yy, damping_zz_xy, damping_xz_yz, rhs_xy;
    double force_z, torque_z, rhs_z, heat;
  };
  // TwoLanes::load reads two neighbouring members: Vec3's x, y and Sym3's (xx, yy), (zz, xy), (xz, yz).
  static_assert(offsetof(Vec3, y) == offsetof(Vec3, x) + sizeof(double), "PackedSums: Vec3's x and y adjacent");
  static_assert(offsetof(Sym3, yy) == offsetof(Sym3, xx) + sizeof(double) &&
                    offsetof(Sym3, xy) == offsetof(Sym3, zz) + sizeof(double) &&
                    offsetof(Sym3, yz) == offsetof(Sym3, xz) + sizeof(double),
                "PackedSums: Sym3's components in the order xx yy zz xy xz yz");
  static TMS_INLINE PackedSums pack(const ParticleSums& s) {
    using detail::TwoLanes;
    return {TwoLanes::load(&s.force.x),       TwoLanes::load(&s.torque.x),      TwoLanes::load(&s.damping.xx),
            TwoLanes::load(&s.damping.zz),    TwoLanes::load(&s.damping.xz),    TwoLanes::load(&s.damping_rhs.x),
            s.force.z, s.torque.z, s.damping_rhs.z, s.heat};
  }
  static TMS_INLINE ParticleSums unpack(const PackedSums& s) {
    ParticleSums u;
    s.force_xy.store(&u.force.x, &u.force.y), u.force.z = s.force_z;
    s.torque_xy.store(&u.torque.x, &u.torque.y), u.torque.z = s.torque_z;
    u.heat = s.heat;
    s.damping_xx_yy.store(&u.damping.xx, &u.damping.yy), s.damping_zz_xy.store(&u.damping.zz, &u.damping.xy);
    s.damping_xz_yz.store(&u.damping.xz, &u.damping.yz);
    s.rhs_xy.store(&u.damping_rhs.x, &u.damping_rhs.y), u.damping_rhs.z = s.rhs_z;
    return u;
  }
  static TMS_INLINE void add_pair_common(PackedSums& sum, bool is_first, double R, const PairActionExplicit& a) {
    using detail::TwoLanes;
    if (is_first) sum.force_xy = sum.force_xy - TwoLanes::load(&a.force.x), sum.force_z -= a.force.z;
    else sum.force_xy = sum.force_xy + TwoLanes::load(&a.force.x), sum.force_z += a.force.z;
    const double arm = R - a.half_overlap;
    sum.torque_xy = sum.torque_xy - TwoLanes::load(&a.torque_direction.x) * TwoLanes::both(arm);
    sum.torque_z -= a.torque_direction.z * arm;
    if constexpr (couples) {
      if (is_first) sum.torque_xy = sum.torque_xy - TwoLanes::load(&a.couple.x), sum.torque_z -= a.couple.z;
      else sum.torque_xy = sum.torque_xy + TwoLanes::load(&a.couple.x), sum.torque_z += a.couple.z;
    }
    if constexpr (Heat::has_pair_mechanisms && heat_in_pass) {
      if (is_first) sum.heat += a.heat;
      else sum.heat -= a.heat;
    }
  }
  template <class VelocityPointer>
  static TMS_INLINE void add_dashpot(PackedSums& sum, const Sym3& d, const VelocityPointer& velocity, int other) {
    using detail::TwoLanes;
    sum.damping_xx_yy = sum.damping_xx_yy + TwoLanes::load(&d.xx);
    sum.damping_zz_xy = sum.damping_zz_xy + TwoLanes::load(&d.zz);
    sum.damping_xz_yz = sum.damping_xz_yz + TwoLanes::load(&d.xz);
    const Vec3 v = static_cast<Vec3>(velocity[other]);  // d * v: (xx vx + xy vy + xz vz, xy vx + yy vy + yz vz, ...)
    const TwoLanes vx = TwoLanes::both(v.x), vy = TwoLanes::both(v.y), vz = TwoLanes::both(v.z);
    const TwoLanes dv_xy = TwoLanes::of(d.xx, d.xy) * vx + TwoLanes::of(d.xy, d.yy) * vy + TwoLanes::load(&d.xz) * vz;
    sum.rhs_xy = sum.rhs_xy + dv_xy;
    sum.rhs_z += d.xz * v.x + d.yz * v.y + d.zz * v.z;
  }
#endif

  // Lane r's pair action in every lane of a particle (a schedule with several lanes per particle).
  template <class Lanes>
  static TMS_HD TMS_INLINE Vec3 broadcast_vec(const Lanes& lanes, const Vec3& v, unsigned r) {
    return {lanes.broadcast(v.x, r), lanes.broadcast(v.y, r), lanes.broadcast(v.z, r)};
  }
  template <class Lanes>
  static TMS_HD TMS_INLINE PairAction broadcast_action(const Lanes& lanes, const PairAction& a, unsigned r) {
    PairAction b;
    b.force = broadcast_vec(lanes, a.force, r);
    b.torque_direction = broadcast_vec(lanes, a.torque_direction, r);
    b.half_overlap = lanes.broadcast(a.half_overlap, r);
    if constexpr (couples) b.couple = broadcast_vec(lanes, a.couple, r);
    if constexpr (Heat::has_pair_mechanisms) b.heat = lanes.broadcast(a.heat, r);
    if constexpr (implicit) {
      b.normal_damping = lanes.broadcast(a.normal_damping, r);
      b.tangential_damping = lanes.broadcast(a.tangential_damping, r);
      b.normal = broadcast_vec(lanes, a.normal, r);
    }
    return b;
  }

  // ---- per particle ---------------------------------------------------------------------------
  // The particle's contacts with the walls (tms/walls/wall_contact.hpp), added to its sums: every
  // schedule calls this between the pair sums and finish_particle. Nothing without walls.
  template <class View>
  static TMS_HD TMS_INLINE void add_walls(const Constants& c, const View& p, int i, ParticleSums& sum) {
    if constexpr (has_walls) WallContacts<StepPhysics>::add(c, p, i, sum);
    else (void)c, (void)p, (void)i, (void)sum;
  }

  // Surface heat, eq. 11, and the integrator for particle i: writes force, torque and heat flow in
  // place and returns the new position, velocity, spin, temperature and conductivity.
  template <class View>
  static TMS_HD TMS_INLINE ParticleNext finish_particle(const Constants& c, const View& p, int i, ParticleSums& sum) {
    const double R = p.radius[i];
    const unsigned fl = p.flags[i];
    const double dt = c.dt;
    ParticleNext out{p.position[i], p.velocity[i], p.angular_velocity[i], p.temperature[i], p.conductivity[i]};
    if constexpr (updates_temperature_in_pass) {
      if constexpr (Heat::has_particle_mechanisms)
        sum.heat += Heat::particle_heat(c.heat, SurfaceContext{R, out.T, c.environment_temperature, fl});
      const double T = out.T;
      const int m = material_of(p, i);
      out.T = T + dt * sum.heat / (p.thermal_mass[i] * Heat::heat_capacity(c.heat, m, T));  // eq. 11
      out.kappa = Heat::conductivity(c.heat, m, out.T);
    }
    p.force[i] = sum.force;
    p.torque[i] = sum.torque;
    if constexpr (heat_in_pass) p.heat_flow[i] = sum.heat;  // else the sub-steps write it
    if (!(fl & flag::fixed)) {
      const ParticleUpdate u{dt, p.mass[i], 0.4 * p.mass[i] * R * R, sum.force, sum.torque, sum.damping,
                             sum.damping_rhs};
      Integ::template advance<implicit>(u, out.x, out.v, out.w);
    }
    return out;
  }
  // The sums a particle starts from (its body force).
  template <class View>
  static TMS_HD TMS_INLINE ParticleSums start_sums(const Constants& c, const View& p, int i) {
    ParticleSums sum;
    sum.force = p.mass[i] * c.gravity;
    return sum;
  }

  // ---- heat step limit ------------------------------------------------------------------------
  // G_ij of listed pair (i, j) [W/K] (0 where no pair mechanism acts), and a particle's own
  // conductance to the environment and heat capacity C_i = m_i c_p(T_i) [J/K].
  template <class View>
  static TMS_HD TMS_INLINE double pair_conductance(const Constants& c, const View& p, int i, int j) {
    ContactGeometry geo;
    make_geometry(p, i, j, c.dt, geo);
    return geo.overlap > -heat_range_of(c) ? Heat::pair_conductance(c.heat, geo) : 0.0;
  }
  // surface_conductance counts the isothermal walls' at the current positions; environment_conductance
  // is the surface mechanisms' alone.
  template <class View>
  static TMS_HD TMS_INLINE double surface_conductance(const Constants& c, const View& p, int i) {
    const double g = environment_conductance(c, p, i);
    if constexpr (has_walls) return g + WallContacts<StepPhysics>::conductance(c, p, i);  // to isothermal walls
    else return g;
  }
  template <class View>
  static TMS_HD TMS_INLINE double environment_conductance(const Constants& c, const View& p, int i) {
    return Heat::particle_conductance(c.heat, SurfaceContext{p.radius[i], p.temperature[i], c.environment_temperature, p.flags[i]});
  }

  // ---- heat on its own clock (tms/core/heat_substeps.hpp) ---------------------------------------
  // The isothermal walls' conductance to particle i that the step's pass stored [W/K] (0 without walls).
  static TMS_HD TMS_INLINE double stored_wall_conductance(const Constants& c, int i) {
    if constexpr (has_walls && stores_conductance) return WallContacts<StepPhysics>::stored_conductance(c, i);
    else return (void)c, (void)i, 0.0;
  }
  // Adds the isothermal walls' heat into particle i at its sub-step temperature T to q, after its pairs
  // (the explicit update's order); n sub-steps in the step, `first` the first of them. Nothing without walls.
  static TMS_HD TMS_INLINE void add_wall_substep_heat(const Constants& c, int i, double T, double n, bool first,
                                                      double& q) {
    if constexpr (has_walls && stores_conductance) WallContacts<StepPhysics>::add_substep_heat(c, i, T, n, first, q);
    else (void)c, (void)i, (void)T, (void)n, (void)first, (void)q;
  }
  template <class View>
  static TMS_HD TMS_INLINE double heat_capacity(const Constants& c, const View& p, int i) {
    return p.thermal_mass[i] * Heat::heat_capacity(c.heat, material_of(p, i), p.temperature[i]);
  }

 private:
  template <class G>
  static TMS_HD TMS_INLINE double pair_heat_or_conductance(const Constants& c, const G& g) {
    if constexpr (heat_in_pass) return Heat::pair_heat(c.heat, g);
    else return Heat::pair_conductance(c.heat, g);
  }
  static TMS_HD TMS_INLINE double law_range_of(const Constants& c) {
    if constexpr (law_gapped) return c.law_range;
    else return (void)c, 0.0;
  }
  static TMS_HD TMS_INLINE double heat_range_of(const Constants& c) {
    if constexpr (heat_gapped) return c.heat_range;
    else return (void)c, 0.0;
  }
  template <class View, class... F>
  static TMS_HD TMS_INLINE void load_pair_fields(const View& p, int i, int j, ContactGeometryWith<F...>& g) {
    ((g.template values<F>() = {p.template get<F>()[i], p.template get<F>()[j]}), ...);
  }
  static TMS_HD TMS_INLINE void set_force(PairAction& a, const force_type& f, const ContactGeometry& g) {
    a.force = f.force;
    a.torque_direction = cross(g.normal, f.tangential);
    a.half_overlap = 0.5 * g.overlap;
    if constexpr (couples) a.couple = f.couple;
  }
  static TMS_HD TMS_INLINE void set_damping(PairAction& a, const force_type& f, const ContactGeometry& g) {
    if constexpr (implicit) {
      a.normal_damping = f.normal_damping;
      a.tangential_damping = f.tangential_damping;
      a.normal = g.normal;
    } else {
      (void)a, (void)f, (void)g;
    }
  }
};

}  // namespace tms
