// tms/walls/wall_system.hpp: a simulation's walls on its backend: every (particle, wall) contact's
// state (a slot per pair, tms/walls/wall_contact.hpp), the walls as the kernels read them, their
// motion (tms/walls/motion.hpp, advanced on the host after every step) and their outputs, reduced
// deterministically from the slots' actions. Simulation holds one (Simulation::walls()); without a
// Walls policy it is an empty class.
//
//   const tms::WallReport r = sim.walls().report(punch);   // force, torque, heat flow, pressure, ...
//   sim.walls().set_pressure(punch, 50e6);                 // a punch's target, between steps
//   sim.walls().set_velocity(lid, {0, 0, -1e-6});          // a prescribed velocity, between steps
//
// A report's forces are those of the last step: the law's forces on the wall and, for implicit
// (sintering) laws, the dashpots' C (v_i - v_w) with the particles' velocities after that step.
// Memory: one slot per (particle, wall): the law's state, a flag and the action (56 B, 120 B with an
// implicit law) per particle and wall, and 8 B more for its conductance where heat is sub-stepped.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/core/step_hooks.hpp"
#include "tms/core/vec3.hpp"
#include "tms/walls/motion.hpp"
#include "tms/walls/wall_action.hpp"
#include "tms/walls/wall_contact.hpp"
#include "tms/walls/walls.hpp"

namespace tms {

template <class B, class Physics, class Storage, class Policy = typename Physics::walls_type>
class WallSystem;

// Without walls.
template <class B, class Physics, class Storage>
class WallSystem<B, Physics, Storage, NoWalls> {
 public:
  using set_type = WallSet<>;
  std::size_t size() const { return 0; }
  std::size_t memory_bytes() const { return 0; }
};

template <class B, class Physics, class Storage, class... G>
class WallSystem<B, Physics, Storage, Walls<G...>> {
 public:
  using set_type = WallSet<G...>;
  using state_type = typename Physics::state_type;
  using action_type = WallAction<Physics::implicit>;
  using Constants = typename Physics::Constants;
  using view_type = typename ParticleArrays<B, Storage>::view_type;
  static constexpr int kinds = sizeof...(G);
  template <class T>
  using vec = typename B::template vector<T>;

  // ---- set-up (Simulation calls these) ------------------------------------------------------
  // The walls of a simulation of n particles whose law table describes `materials` materials.
  void assign(const B& backend, const set_type& walls, std::size_t n, int materials) {
    backend_ = backend;
    set_ = walls;
    initial_ = walls;
    n_ = n;
    const std::size_t count = set_.size();
    motion_.assign(count, WallMotionState{});
    dashpot_.assign(count, 0.0);
    area_.assign(count, 0.0);
    mass_.assign(count, 0.0);
    approach_.assign(count, 0.0);
    row_.assign(count, 0);
    int first = 0;
    for (int k = 0; k < kinds; ++k) {
      first_[static_cast<std::size_t>(k)] = first;
      first += set_.count(k);
    }
    wall_of_row_.assign(count, 0);
    for (int w = 0; w < static_cast<int>(count); ++w) {
      const std::size_t u = static_cast<std::size_t>(w);
      row_[u] = first_[static_cast<std::size_t>(set_.kind(w))] + set_.index_in_kind(w);
      wall_of_row_[static_cast<std::size_t>(row_[u])] = w;
      set_.visit(w, [&](const auto& wall) {
        using S = std::remove_cvref_t<decltype(wall.shape)>;
        if (wall.material >= materials)
          throw std::invalid_argument("tms::Simulation: wall " + std::to_string(w) + " (" + S::name + ") has material " +
                                      std::to_string(wall.material) + "; allowed: 0 to " + std::to_string(materials - 1) +
                                      " (the Simulation's materials policy: the law table's entry (particle material, "
                                      "wall material) gives the contact law)");
        if (wall.motion.kind == WallMotion::Kind::velocity) motion_[u].velocity = wall.motion.velocity;
        if constexpr (FlatWallGeometry<S>) {
          area_[u] = S::area(wall.shape);
          if (wall.motion.kind == WallMotion::Kind::pressure) {
            const PressureControl& c = wall.motion.control;
            if (c.area > 0) area_[u] = c.area;
            motion_[u].pressure = c.pressure;
            dashpot_[u] = c.pressure * area_[u] / c.approach_speed;
            mass_[u] = c.mass;
            approach_[u] = c.approach_speed;
          }
        }
      });
    }
    const std::size_t slots = count * n;
    state_.resize(slots);
    flag_.resize(slots);
    action_.resize(slots);
    if constexpr (Physics::stores_conductance) conductance_.resize(slots);
    dirty_ = true;
  }

  // Puts the walls where the kernels read them and, at the start of a run, gives every touching
  // (particle, wall) its start state (initial_state(..., at_start = true): stress-free, eq. 16).
  void start(const view_type& p, Constants& c, bool at_start) {
    upload(c);
    view_ = p;
    if (!at_start || set_.empty()) return;
    const Constants cc = c;
    const view_type pv = p;
    parallel_for(backend_, n_, TMS_LAMBDA(std::size_t i) { WallContacts<Physics>::start(cc, pv, static_cast<int>(i)); });
  }
  // Before a step: walls changed between steps (set_velocity) go to the kernels.
  void before_step(Constants& c) {
    if (dirty_) upload(c);
  }
  // After a step (p: the particles as it left them): every moving wall advances (tms/walls/motion.hpp).
  // sums: how a punch's load is summed (tms/core/step_hooks.hpp: over every rank where distributed).
  template <class Sums = LocalStep>
  void after_step(const view_type& p, Constants& c, double dt, Sums&& sums = Sums{}) {
    view_ = p;
    bool moved = false;
    for (int w = 0; w < static_cast<int>(set_.size()); ++w) {
      const std::size_t u = static_cast<std::size_t>(w);
      WallMotionState& m = motion_[u];
      set_.visit(w, [&](auto& wall) {
        using S = std::remove_cvref_t<decltype(wall.shape)>;
        if (wall.motion.kind == WallMotion::Kind::fixed) return;
        if constexpr (FlatWallGeometry<S>) {
          if (wall.motion.kind == WallMotion::Kind::pressure) {
            const Vec3 n = S::face_normal(wall.shape);
            const double load = -force_along(w, n, sums), speed = m.speed;
            m.speed = detail::punch_speed(speed, m.pressure * area_[u], dashpot_[u], mass_[u], load, dt);
            detail::check_chatter(w, set_.name(w), m, m.speed - speed, load - m.load, dt, approach_[u], m.pressure * area_[u]);
            m.load = load;
            m.velocity = m.speed * n;
            m.travel += dt * m.speed;
          }
        }
        m.displacement += dt * m.velocity;
        place(w, wall);
        moved = true;
      });
    }
    if (moved) upload(c);
  }

  // ---- outputs and control ------------------------------------------------------------------
  std::size_t size() const { return set_.size(); }
  // The walls where they are now (moved walls translated), for drawing (tms/io/wall_vtk.hpp).
  const set_type& set() const { return set_; }
  const WallMotionState& motion(int w) const { return motion_.at(static_cast<std::size_t>(w)); }

  // sums: as after_step's (a tms::distributed run passes its own; the call is then collective).
  template <class Sums = LocalStep>
  WallReport report(int w, Sums&& sums = Sums{}) const {
    WallReport r;
    r.wall = w;
    const std::size_t u = static_cast<std::size_t>(w);
    r.shape = set_.name(w);  // checks w
    const WallMotionState& m = motion_[u];
    r.displacement = m.displacement;
    r.velocity = m.velocity;
    r.force = {force_along(w, {1, 0, 0}, sums), force_along(w, {0, 1, 0}, sums), force_along(w, {0, 0, 1}, sums)};
    r.torque = {torque_along(w, {1, 0, 0}, sums), torque_along(w, {0, 1, 0}, sums), torque_along(w, {0, 0, 1}, sums)};
    r.heat_flow = heat_flow(w, sums);
    r.contacts = contact_count(w, sums);
    r.area = area_[u];
    set_.visit(w, [&](const auto& wall) {
      using S = std::remove_cvref_t<decltype(wall.shape)>;
      r.position = S::reference_point(wall.shape);
      if constexpr (FlatWallGeometry<S>) {
        r.load = 0.0 - force_along(w, S::face_normal(wall.shape), sums);  // a wall without load reports 0, not -0
        r.pressure = r.area > 0 ? r.load / r.area : 0.0;
        if (wall.motion.kind == WallMotion::Kind::pressure) {
          r.target_pressure = m.pressure;
          r.travel = m.travel;
        }
      }
    });
    return r;
  }
  template <class Sums = LocalStep>
  std::vector<WallReport> reports(Sums&& sums = Sums{}) const {
    std::vector<WallReport> out;
    for (int w = 0; w < static_cast<int>(size()); ++w) out.push_back(report(w, sums));
    return out;
  }

  // A fixed or velocity-driven wall's velocity from the next step on [m/s].
  void set_velocity(int w, const Vec3& v) {
    set_.visit(w, [&](auto& wall) {
      using S = std::remove_cvref_t<decltype(wall.shape)>;
      const std::string who = "tms::WallSystem::set_velocity: wall " + std::to_string(w) + " (" + S::name + ")";
      if (wall.motion.kind == WallMotion::Kind::pressure)
        throw std::invalid_argument(who + " is pressure-controlled: set its pressure (set_pressure) instead");
      WallMotion m = WallMotion::moving(v);
      detail::check_motion(m, S::flat, 0.0, who);
      wall.motion = m;
    });
    motion_[static_cast<std::size_t>(w)].velocity = v;
    dirty_ = true;
  }
  // A punch's target pressure from the next step on [Pa] (>= 0; its dashpot stays as it was made).
  void set_pressure(int w, double pressure) {
    set_.visit(w, [&](const auto& wall) {
      using S = std::remove_cvref_t<decltype(wall.shape)>;
      const std::string who = "tms::WallSystem::set_pressure: wall " + std::to_string(w) + " (" + S::name + ")";
      if (wall.motion.kind != WallMotion::Kind::pressure)
        throw std::invalid_argument(who + " is not pressure-controlled (made with WallMotion::pressure_controlled)");
      if (!(pressure >= 0) || !std::isfinite(pressure))
        throw std::invalid_argument(who + ": pressure = " + std::to_string(pressure) + " is out of range; allowed: finite and >= 0 Pa");
    });
    motion_[static_cast<std::size_t>(w)].pressure = pressure;
  }

  std::size_t memory_bytes() const {
    std::size_t b = allocated_bytes(state_, flag_, action_, conductance_);
    std::apply([&](const auto&... d) { ((b += allocated_bytes(d)), ...); }, device_);
    return b;
  }

  // ---- checkpoints --------------------------------------------------------------------------
  std::vector<WallContactRecord<state_type>> contact_records() const {
    const std::vector<unsigned char> fl = to_host(backend_, flag_);
    const std::vector<state_type> st = to_host(backend_, state_);
    const std::vector<action_type> ac = to_host(backend_, action_);
    std::vector<WallContactRecord<state_type>> out;
    for (std::size_t s = 0; s < fl.size(); ++s) {
      if (fl[s] == 0) continue;
      WallContactRecord<state_type> r;
      r.wall = wall_of_row_[s / n_];
      r.particle = static_cast<int>(s % n_);
      r.flag = fl[s];
      r.state = st[s];
      static_cast<WallAction<false>&>(r.action) = ac[s];
      if constexpr (Physics::implicit) r.action = ac[s];
      out.push_back(r);
    }
    return out;
  }
  std::vector<WallMotionState> motion_records() const { return motion_; }

  // Continues from a checkpoint taken of a run made with the same WallSet (the walls as they were at
  // its start): the walls move to where the checkpoint has them, the slots take its contacts.
  void restore(const std::vector<WallContactRecord<state_type>>& records, const std::vector<WallMotionState>& motions,
               Constants& c) {
    if (motions.size() != set_.size())
      throw std::invalid_argument("tms::Simulation: the checkpoint holds " + std::to_string(motions.size()) +
                                  " walls, this simulation " + std::to_string(set_.size()) +
                                  " (resume with the WallSet the run started with)");
    motion_ = motions;
    for (int w = 0; w < static_cast<int>(set_.size()); ++w) set_.visit(w, [&](auto& wall) { place(w, wall); });
    std::vector<unsigned char> fl(set_.size() * n_, 0);
    std::vector<state_type> st(fl.size());
    std::vector<action_type> ac(fl.size());
    for (const auto& r : records) {
      if (r.wall < 0 || static_cast<std::size_t>(r.wall) >= set_.size() || r.particle < 0 ||
          static_cast<std::size_t>(r.particle) >= n_)
        throw std::invalid_argument("tms::Simulation: the checkpoint has a contact of wall " + std::to_string(r.wall) +
                                    " and particle " + std::to_string(r.particle) + ", which this simulation does not have");
      const std::size_t s = static_cast<std::size_t>(row_[static_cast<std::size_t>(r.wall)]) * n_ + static_cast<std::size_t>(r.particle);
      fl[s] = r.flag;
      st[s] = r.state;
      if constexpr (Physics::implicit) ac[s] = r.action;
      else ac[s] = static_cast<const WallAction<false>&>(r.action);
    }
    from_host(backend_, fl, flag_);
    from_host(backend_, st, state_);
    from_host(backend_, ac, action_);
    upload(c);
  }

  // ---- implementation (public: nvcc's extended lambdas may not live in private members) -------
  // The force of one slot's contact on the wall: the law's, plus an implicit dashpot's C (v_i - v_w).
  static TMS_HD TMS_INLINE Vec3 reaction(const action_type& a, const view_type& p, std::size_t i, const Vec3& wall_velocity) {
    if constexpr (Physics::implicit) {
      if (a.normal_damping != 0.0 || a.tangential_damping != 0.0)
        return a.force + Sym3::dashpot(a.normal, a.normal_damping, a.tangential_damping) *
                             (static_cast<Vec3>(p.velocity[i]) - wall_velocity);
    } else {
      (void)p, (void)i, (void)wall_velocity;
    }
    return a.force;
  }
  static TMS_HD TMS_INLINE Vec3 reaction_torque(const action_type& a, const view_type& p, std::size_t i,
                                                const Vec3& wall_velocity) {
    if constexpr (Physics::implicit) {
      if (a.normal_damping != 0.0 || a.tangential_damping != 0.0)
        return a.torque + cross(a.arm, reaction(a, p, i, wall_velocity) - a.force);
    } else {
      (void)p, (void)i, (void)wall_velocity;
    }
    return a.torque;
  }
  // The particles' force on wall w along the unit vector e [N], and the torque's component along e [N m];
  // sums: how the per-particle parts are summed (tms/core/step_hooks.hpp).
  template <class Sums = LocalStep>
  double force_along(int w, const Vec3& e, Sums&& sums = Sums{}) const { return reaction_along(w, e, false, sums); }
  template <class Sums = LocalStep>
  double torque_along(int w, const Vec3& e, Sums&& sums = Sums{}) const { return reaction_along(w, e, true, sums); }
  template <class Sums>
  double reaction_along(int w, const Vec3& e, bool torque, Sums&& sums) const {
    const action_type* a = raw(action_);
    const std::size_t base = row_base(w);
    const view_type p = view_;
    const Vec3 vw = motion_[static_cast<std::size_t>(w)].velocity;
    return sums.particle_sum(backend_, n_, TMS_LAMBDA(std::size_t i) {
      const action_type& s = a[base + i];
      return dot(torque ? reaction_torque(s, p, i, vw) : reaction(s, p, i, vw), e);
    });
  }
  template <class Sums = LocalStep>
  double heat_flow(int w, Sums&& sums = Sums{}) const {
    const action_type* a = raw(action_);
    const std::size_t base = row_base(w);
    return sums.particle_sum(backend_, n_, TMS_LAMBDA(std::size_t i) { return a[base + i].heat; });
  }
  template <class Sums = LocalStep>
  std::size_t contact_count(int w, Sums&& sums = Sums{}) const {
    const unsigned char* f = raw(flag_);
    const std::size_t base = row_base(w);
    return static_cast<std::size_t>(
        sums.particle_sum(backend_, n_, TMS_LAMBDA(std::size_t i) { return f[base + i] == wall_live_flag ? 1.0 : 0.0; }));
  }

 private:
  // Wall w where its displacement puts it: its start shape translated (computed from the start every
  // time, so that a resumed run puts it at the same bits as the run that went on).
  template <class S>
  void place(int w, Wall<S>& wall) const {
    wall.shape = initial_.template of<S>()[static_cast<std::size_t>(initial_.index_in_kind(w))].shape;
    S::translate(wall.shape, motion_[static_cast<std::size_t>(w)].displacement);
  }
  std::size_t row_base(int w) const {
    if (w < 0 || static_cast<std::size_t>(w) >= set_.size())
      throw std::out_of_range("tms::WallSystem: wall " + std::to_string(w) + " does not exist; allowed: 0 to " +
                              std::to_string(static_cast<long>(set_.size()) - 1));
    return static_cast<std::size_t>(row_[static_cast<std::size_t>(w)]) * n_;
  }
  // The walls of every kind to the backend, and their views into the step's constants.
  void upload(Constants& c) {
    upload_kinds(c, std::index_sequence_for<G...>{});
    c.walls.state = raw(state_);
    c.walls.flag = raw(flag_);
    c.walls.action = raw(action_);
    if constexpr (Physics::stores_conductance) c.walls.conductance = raw(conductance_);
    c.walls.particles = n_;
    dirty_ = false;
  }
  template <std::size_t... K>
  void upload_kinds(Constants& c, std::index_sequence<K...>) {
    (upload_kind<K>(c), ...);
  }
  template <std::size_t K>
  void upload_kind(Constants& c) {
    using S = std::tuple_element_t<K, std::tuple<G...>>;
    const auto& walls = set_.template of<S>();
    std::vector<DeviceWall<S>> host(walls.size());
    for (std::size_t k = 0; k < walls.size(); ++k) {
      const int w = wall_of_row_[static_cast<std::size_t>(first_[K]) + k];
      DeviceWall<S>& d = host[k];
      d.shape = walls[k].shape;
      d.reference = S::reference_point(walls[k].shape);
      d.velocity = motion_[static_cast<std::size_t>(w)].velocity;
      d.material = walls[k].material;
      d.isothermal = walls[k].thermal.is_isothermal() ? 1 : 0;
      d.temperature = walls[k].thermal.temperature;
      d.conductivity = walls[k].thermal.conductivity;
    }
    auto& device = std::get<K>(device_);
    from_host(backend_, host, device);
    auto& view = detail::pack_get<K>(c.walls.kinds);
    view.walls = raw(device);
    view.count = static_cast<int>(walls.size());
    view.first = first_[K];
  }

  B backend_{};
  set_type set_, initial_;  // the walls now and at the start
  std::vector<WallMotionState> motion_;
  std::vector<double> dashpot_, area_, mass_, approach_;  // per wall: a punch's c [kg/s], M [kg], v_0 [m/s]; a flat wall's area
  std::vector<int> row_, wall_of_row_;          // per wall its slot row, per row its wall
  std::array<int, sizeof...(G)> first_{};       // per kind its first row
  std::tuple<vec<DeviceWall<G>>...> device_;
  vec<state_type> state_;
  vec<unsigned char> flag_;
  vec<action_type> action_;
  vec<double> conductance_;  // per slot: G_w of the step (heat sub-stepped only; else empty)
  std::size_t n_ = 0;
  view_type view_{};  // the particles as the last step left them (the implicit dashpots' velocities)
  bool dirty_ = true;
};

}  // namespace tms
