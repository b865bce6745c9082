// tms/walls/wall_contact.hpp: the particle-wall contacts of one particle in one step, through the same
// contact laws and pair heat mechanisms as its pairs, written once and called by every step schedule
// through StepPhysics::add_walls (between the pair sums and finish_particle).
//
// The wall is the pair's partner j: n points from the particle to the nearest point of the wall's
// surface, the overlap is R_i - d (d the centre's distance to the surface), the effective radius is
// R_i and the effective mass m_i (the wall's are infinite), the relative velocity is the wall's minus
// the particle's, the lever arm to the contact point d = R_i - delta (the contact point lies on the
// wall's surface), and the wall does not spin. Its temperature and conductivity are an isothermal
// wall's own, an adiabatic wall's the particle's (so no heat flows). The law's parameters are the
// table's entry for (the particle's material, the wall's material).
//
// Each (particle, wall) keeps its contact state in a slot of its own (slot = wall row x particles + i),
// written by that particle alone, so the walls need no atomics and runs stay bit-identical. A slot's
// action (the force, torque and heat the wall receives) is kept for the walls' outputs, which are
// reduced from it deterministically (tms/walls/wall_system.hpp).
//
// Heat on its own clock (tms::HeatSubsteps, tms/core/heat_substeps.hpp): the step's pass stores each
// slot's conductance G_w (0 where no heat flows) instead of its heat; every sub-step then adds
// G_w (T_w - T_i) to the particle's heat, in the walls' order after its pairs (so that one sub-step is
// the explicit update bit for bit), and the slot's heat flow is the sub-steps' mean. The stored G_w
// enter the sub-step count's stability limit (stored_conductance).
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"
#include "tms/core/detail/param_pack.hpp"
#include "tms/core/fields.hpp"
#include "tms/core/vec3.hpp"
#include "tms/walls/wall_action.hpp"
#include "tms/walls/walls.hpp"

namespace tms {

// One wall as the kernels read it this step.
template <class G>
struct DeviceWall {
  G shape;                  // where it is this step
  Vec3 reference;           // the point its torque is taken about [m]
  Vec3 velocity;            // [m/s]
  double temperature = 0;   // T_w [K] (isothermal)
  double conductivity = 0;  // kappa_w [W/(m K)] (isothermal)
  int material = 0;
  unsigned char isothermal = 0;
};

// The walls of one shape: count of them from `walls`, their slot rows from `first`.
template <class G>
struct WallKindView {
  using shape_type = G;
  const DeviceWall<G>* walls = nullptr;
  int count = 0;
  int first = 0;
};

// What the step's kernels read of the walls.
template <class State, bool Implicit, class... G>
struct WallData {
  detail::ParamPack<WallKindView<G>...> kinds{};
  State* state = nullptr;                 // per slot: the law's history
  unsigned char* flag = nullptr;          // per slot: 0, wall_live_flag or wall_heat_only_flag
  WallAction<Implicit>* action = nullptr; // per slot
  double* conductance = nullptr;          // per slot: G_w [W/K] of this step (heat sub-stepped only)
  std::size_t particles = 0;              // slots per wall row
};

// The walls' part of StepPhysics::Constants: a member `walls` with walls, nothing without.
template <class Walls, class State, bool Implicit>
struct WallConstantsBase {};
template <class State, bool Implicit, class... G>
struct WallConstantsBase<Walls<G...>, State, Implicit> {
  WallData<State, Implicit, G...> walls;
};

// The per-particle wall physics of a StepPhysics.
template <class Physics>
struct WallContacts {
  using Constants = typename Physics::Constants;
  using Sums = typename Physics::ParticleSums;
  using Law = typename Physics::law_type;
  using Heat = typename Physics::heat_type;
  using state_type = typename Physics::state_type;
  using geometry_type = typename Physics::geometry_type;
  using force_type = typename Physics::force_type;
  using law_params = typename Physics::law_params;
  using Action = WallAction<Physics::implicit>;
  static constexpr int kinds = Physics::walls_type::kind_count;

  // Adds particle i's wall contacts to its sums and keeps each slot's state and action.
  template <class View>
  static TMS_HD TMS_INLINE void add(const Constants& c, const View& p, int i, Sums& sum) {
    visit<AddOp>(c, p, i, sum, std::make_index_sequence<kinds>{});
  }
  // At the start of a run: particle i's slots, the touching ones with the law's start state
  // (initial_state(..., at_start = true): stress-free, eq. 16), the others empty.
  template <class View>
  static TMS_HD TMS_INLINE void start(const Constants& c, const View& p, int i) {
    Sums unused;
    visit<StartOp>(c, p, i, unused, std::make_index_sequence<kinds>{});
  }
  // Particle i's conductance to the isothermal walls [W/K] (the heat step limit).
  template <class View>
  static TMS_HD TMS_INLINE double conductance(const Constants& c, const View& p, int i) {
    Sums s;
    visit<ConductanceOp>(c, p, i, s, std::make_index_sequence<kinds>{});
    return s.heat;
  }

  // Heat sub-stepped: the conductance to the isothermal walls that this step's pass stored [W/K].
  static TMS_HD TMS_INLINE double stored_conductance(const Constants& c, int i) {
    double sum = 0.0;
    visit_slots(c, i, [&](const auto& w, std::size_t slot) {
      (void)w;
      sum += c.walls.conductance[slot];
    });
    return sum;
  }
  // Heat sub-stepped: adds the walls' heat at the sub-step's temperature T of particle i to q, and
  // keeps each slot's share of the step's mean heat flow into the wall (first: the step's first
  // sub-step, n: their count).
  static TMS_HD TMS_INLINE void add_substep_heat(const Constants& c, int i, double T, double n, bool first, double& q) {
    visit_slots(c, i, [&](const auto& w, std::size_t slot) {
      const double G = c.walls.conductance[slot];
      if (G == 0.0) return;  // no heat flows (adiabatic, apart, or no isothermal contact)
      const double qw = G * (w.temperature - T);  // into the particle
      q += qw;
      const double into_wall = -(qw / n);
      c.walls.action[slot].heat = first ? into_wall : c.walls.action[slot].heat + into_wall;
    });
  }

  // The geometry of particle i against wall w whose surface is s (tms/contact/geometry.hpp).
  template <class G, class View>
  static TMS_HD TMS_INLINE void make_geometry(const Constants& c, const View& p, int i, const DeviceWall<G>& w,
                                              const WallSurface& s, geometry_type& g) {
    const double R = p.radius[i];
    g.normal = s.direction;
    g.distance = s.distance;
    g.overlap = R - s.distance;
    g.radius_i = R;
    g.radius_j = HUGE_VAL;
    g.effective_radius = R;
    g.effective_mass = p.mass[i];
    g.relative_velocity = w.velocity - static_cast<Vec3>(p.velocity[i]);
    const Vec3 w_i = p.angular_velocity[i];
    g.contact_velocity = g.relative_velocity - cross(w_i, s.distance * g.normal);  // arm R - delta
    g.temperature_i = p.temperature[i];
    g.conductivity_i = p.conductivity[i];
    g.temperature_j = w.isothermal ? w.temperature : g.temperature_i;
    g.conductivity_j = w.isothermal ? w.conductivity : g.conductivity_i;
    g.dt = c.dt;
    if constexpr (!std::is_same_v<geometry_type, ContactGeometry>) load_fields(p, i, g);
  }

 private:
  template <class View>
  static TMS_HD TMS_INLINE const law_params& law_of(const Constants& c, const View& p, int i, int wall_material) {
    if constexpr (Physics::materials == 1) return (void)p, (void)i, (void)wall_material, c.law.only;
    else return c.law(p.material[i], wall_material);
  }
  static TMS_HD TMS_INLINE double law_range(const Constants& c) {
    if constexpr (Physics::law_gapped) return c.law_range;
    else return (void)c, 0.0;
  }
  static TMS_HD TMS_INLINE double heat_range(const Constants& c) {
    if constexpr (Physics::heat_gapped) return c.heat_range;
    else return (void)c, 0.0;
  }
  // The wall side of a law's pair_fields: their defaults (a wall has none of its own; its spin is 0).
  template <class View, class... F>
  static TMS_HD TMS_INLINE void load_fields(const View& p, int i, ContactGeometryWith<F...>& g) {
    ((g.template values<F>() = {p.template get<F>()[i], default_value<F>()}), ...);
  }
  template <class F>
  static TMS_HD TMS_INLINE typename F::value_type default_value() {
    constexpr double d = field_default<F>();
    if constexpr (std::is_same_v<typename F::value_type, Vec3>) return Vec3{d, d, d};
    else return static_cast<typename F::value_type>(d);
  }

  // Runs Op on every wall of every kind for particle i, in the order of the kinds and then the walls.
  template <class Op, class View, std::size_t... K>
  static TMS_HD TMS_INLINE void visit(const Constants& c, const View& p, int i, Sums& sum, std::index_sequence<K...>) {
    (visit_kind<Op, K>(c, p, i, sum), ...);
  }
  template <class Op, std::size_t K, class View>
  static TMS_HD TMS_INLINE void visit_kind(const Constants& c, const View& p, int i, Sums& sum) {
    const auto& kind = detail::pack_get<K>(c.walls.kinds);
    for (int k = 0; k < kind.count; ++k) Op::apply(c, p, i, kind.walls[k], slot_of(c, kind.first + k, i), sum);
  }
  static TMS_HD TMS_INLINE std::size_t slot_of(const Constants& c, int row, int i) {
    return static_cast<std::size_t>(row) * c.walls.particles + static_cast<std::size_t>(i);
  }
  // Runs f(wall, slot) on particle i's slots, in the same order as visit.
  template <class F>
  static TMS_HD TMS_INLINE void visit_slots(const Constants& c, int i, F&& f) {
    visit_slots_of(c, i, f, std::make_index_sequence<kinds>{});
  }
  template <class F, std::size_t... K>
  static TMS_HD TMS_INLINE void visit_slots_of(const Constants& c, int i, F& f, std::index_sequence<K...>) {
    (visit_slots_of_kind<K>(c, i, f), ...);
  }
  template <std::size_t K, class F>
  static TMS_HD TMS_INLINE void visit_slots_of_kind(const Constants& c, int i, F& f) {
    const auto& kind = detail::pack_get<K>(c.walls.kinds);
    for (int k = 0; k < kind.count; ++k) f(kind.walls[k], slot_of(c, kind.first + k, i));
  }

  // Which mechanisms act at this overlap: the law (within its range), heat (an isothermal wall within
  // the pair heat mechanisms' range).
  template <class G>
  static TMS_HD TMS_INLINE void acting(const Constants& c, const DeviceWall<G>& w, double overlap, bool& law_acts,
                                       bool& heat_acts) {
    law_acts = overlap > -law_range(c);
    heat_acts = Heat::has_pair_mechanisms && w.isothermal && overlap > -heat_range(c);
  }

  struct AddOp {
    template <class G, class View>
    static TMS_HD TMS_INLINE void apply(const Constants& c, const View& p, int i, const DeviceWall<G>& w,
                                        std::size_t slot, Sums& sum) {
      const Vec3 x = p.position[i];
      const WallSurface s = G::nearest(w.shape, x);
      const double overlap = p.radius[i] - s.distance;
      bool law_acts, heat_acts;
      acting(c, w, overlap, law_acts, heat_acts);
      unsigned char* flag = c.walls.flag;
      if constexpr (Physics::stores_conductance) c.walls.conductance[slot] = 0.0;  // set below where heat flows
      if (!law_acts && !heat_acts) {
        if (flag[slot] != 0) {  // the contact has just ended: nothing acts any more
          flag[slot] = 0;
          c.walls.action[slot] = Action{};
        }
        return;
      }
      geometry_type g;
      make_geometry(c, p, i, w, s, g);
      Action a{};
      if (law_acts) {
        const law_params& law = law_of(c, p, i, w.material);
        state_type st = flag[slot] == wall_live_flag ? c.walls.state[slot] : Law::initial_state(law, g, false);
        const force_type f = Law::eval(law, g, st);
        c.walls.state[slot] = st;
        const Vec3 arm = s.distance * g.normal;  // centre to contact point
        sum.force -= f.force;
        sum.torque -= cross(arm, f.tangential);  // (d n) x (-F_t)
        a.force = f.force;
        a.torque = cross(x + arm - w.reference, f.force);
        if constexpr (Physics::couples) {
          sum.torque -= f.couple;
          a.torque += f.couple;
        }
        if constexpr (Physics::implicit) {
          if (f.normal_damping != 0.0 || f.tangential_damping != 0.0) {
            const Sym3 d = Sym3::dashpot(g.normal, f.normal_damping, f.tangential_damping);
            sum.damping += d;
            sum.damping_rhs += d * w.velocity;
            a.normal = g.normal;
            a.arm = x + arm - w.reference;
            a.normal_damping = f.normal_damping;
            a.tangential_damping = f.tangential_damping;
          }
        }
      }
      if constexpr (Heat::has_pair_mechanisms) {
        if (heat_acts) {
          if constexpr (Physics::heat_in_pass) {
            const double q = Heat::pair_heat(c.heat, g);  // into the particle
            sum.heat += q;
            a.heat = -q;
          } else {
            c.walls.conductance[slot] = Heat::pair_conductance(c.heat, g);  // the sub-steps' (a.heat: theirs)
          }
        }
      }
      flag[slot] = law_acts ? wall_live_flag : wall_heat_only_flag;
      c.walls.action[slot] = a;
    }
  };

  struct StartOp {
    template <class G, class View>
    static TMS_HD TMS_INLINE void apply(const Constants& c, const View& p, int i, const DeviceWall<G>& w,
                                        std::size_t slot, Sums&) {
      const WallSurface s = G::nearest(w.shape, static_cast<Vec3>(p.position[i]));
      bool law_acts, heat_acts;
      acting(c, w, p.radius[i] - s.distance, law_acts, heat_acts);
      c.walls.action[slot] = Action{};
      if (!law_acts) {
        c.walls.state[slot] = state_type{};
        c.walls.flag[slot] = 0;
        return;
      }
      geometry_type g;
      make_geometry(c, p, i, w, s, g);
      c.walls.state[slot] = Law::initial_state(law_of(c, p, i, w.material), g, true);
      c.walls.flag[slot] = wall_live_flag;
    }
  };

  struct ConductanceOp {
    template <class G, class View>
    static TMS_HD TMS_INLINE void apply(const Constants& c, const View& p, int i, const DeviceWall<G>& w,
                                        std::size_t, Sums& sum) {
      if constexpr (Heat::has_pair_mechanisms) {
        const WallSurface s = G::nearest(w.shape, static_cast<Vec3>(p.position[i]));
        bool law_acts, heat_acts;
        acting(c, w, p.radius[i] - s.distance, law_acts, heat_acts);
        if (!heat_acts) return;
        geometry_type g;
        make_geometry(c, p, i, w, s, g);
        sum.heat += Heat::pair_conductance(c.heat, g);
      } else {
        (void)c, (void)p, (void)i, (void)w, (void)sum;
      }
    }
  };
};

}  // namespace tms
