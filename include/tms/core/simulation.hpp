// tms/core/simulation.hpp: Simulation<Backend, ContactLaw, Heat, Integrator, Search, Schedule>, the
// loop template that runs any composition of policies (HOOMD's PotentialPair<Evaluator> is the model).
//
// One step, all on the backend:
//   1. (when the largest displacement exceeds skin/2) rebuild the half Verlet list and carry every
//      contact's state over, keyed by the pair;
//   2. every listed pair: geometry, contact law, pair heat mechanisms (evaluate_pair);
//   3. every particle: its pairs' actions summed in a fixed order (no atomics: bit-identical runs;
//      add_pair), surface heat, translation, rotation and temperature integrated (finish_particle).
// The Schedule policy (tms/core/schedule.hpp) decides how 2 and 3 are laid out: GatherSchedule runs
// them as two passes with the pair results stored in between; FusedSchedule runs one pass over
// particles that evaluates each pair from both sides and stores nothing per pair.
// A guard checks for NaN/Inf and for particles that move too far in one step, and stops the run with a
// message naming the step, the particle and what to change.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tms/concepts.hpp"
#include "tms/contact/geometry.hpp"
#include "tms/core/integrator.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/schedule.hpp"
#include "tms/neighbor/verlet_list.hpp"
#include "tms/thermal/heat_model.hpp"

namespace tms {

// Raised when a run goes numerically unstable; the message says what happened and what to change.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SimulationConfig {
  double time_step = 1e-3;         // dt [s]
  double density = 3950.0;         // true density rho [kg/m^3]: thermal mass rho V (MODEL.md 1)
  double mass_scale = 1.0;         // S_m: mechanical mass S_m rho V (MODEL.md 1; the paper uses 1.8e19)
  double skin = 0.0;               // Verlet skin [m]; 0 = 0.25 x the largest radius
  Vec3 gravity{};                  // body acceleration [m/s^2], on the mechanical mass
  double environment_temperature = 298.15;  // T_env [K] until set otherwise
  std::size_t guard_interval = 100;         // steps between stability checks (0: never)
  double max_step_displacement = 0.05;      // guard: largest |v| dt / R allowed
  bool check_heat_stability = true;         // refuse dt >= min C_i / sum_j G_ij (docs/heat.md)
};

// A contact as the host sees it.
template <class State>
struct ContactRecord {
  int i, j;        // particles, i < j
  double overlap;  // delta [m] (< 0: listed neighbour, not touching)
  bool active;     // touching (has a contact state)
  State state;
};

// Everything a run needs to continue bit-identically: the particles (positions, velocities, spins,
// temperatures, flags), the clock and every contact's state. The neighbour list is rebuilt on resume;
// results do not depend on when it was built (each pair's state is keyed by the pair).
template <class State>
struct Checkpoint {
  ParticleSet particles;
  double time = 0;
  std::size_t steps = 0;
  std::vector<ContactRecord<State>> contacts;  // active contacts only are needed
};

// Neighbour-search policy tag: the half Verlet list over a cell grid.
struct VerletSearch {
  template <Backend B>
  using list = VerletList<B>;
};

template <class S, class B>
concept NeighborSearch = Backend<B> && requires { typename S::template list<B>; } &&
    requires(typename S::template list<B>& l, const B& b, const Vec3* x, const double* r, std::size_t n,
             typename B::template vector<int>& map) {
      l.build(b, x, r, n, 1.0);
      { l.needs_rebuild(b, x, n) } -> std::convertible_to<bool>;
      l.match_previous(b, map);
      { l.view() } -> std::convertible_to<PairListView>;
    };

template <class B, class Law, class Heat = NoHeat, class Integ = Leapfrog, class Search = VerletSearch,
          class Schedule = default_schedule_t<B>>
class Simulation {
  static_assert(Backend<B>, "a backend must name its storage (template <class T> using vector) and a name");
  static_assert(ContactLaw<Law>,
                "a contact law must provide nested Params and trivially copyable State, eval(Params, "
                "ContactGeometry, State&) -> ContactForce and initial_state(Params, ContactGeometry, bool) -> State");
  static_assert(HeatModel<Heat>, "a heat model must provide Params, enabled, heat_capacity, conductivity, "
                                 "pair_heat, pair_conductance, particle_heat and particle_conductance (use tms::Heat<...> or tms::NoHeat)");
  static_assert(Integrator<Integ>, "an integrator must provide moves_particles and advance<Implicit>(ParticleUpdate, x, v, w)");
  static_assert(NeighborSearch<Search, B>,
                "a neighbour search must provide list<B> with build, needs_rebuild, match_previous and view");
  static_assert(PairSchedule<Schedule>, "a schedule must provide `fused` and `name` (tms::GatherSchedule or tms::FusedSchedule)");

 public:
  using backend_type = B;
  using law_type = Law;
  using heat_type = Heat;
  using state_type = typename Law::State;
  using list_type = typename Search::template list<B>;
  using schedule_type = Schedule;
  template <class T>
  using vec = typename B::template vector<T>;
  static constexpr bool implicit = has_implicit_damping<Law>();
  // The explicit heat update has a stability limit wherever some mechanism exchanges heat.
  static constexpr bool heat_checked = Heat::enabled && (Heat::has_pair_mechanisms || Heat::has_particle_mechanisms);

  Simulation(B backend, const ParticleSet& particles, typename Law::Params law, typename Heat::Params heat = {},
             SimulationConfig config = {})
      : Simulation(backend, particles, law, heat, config, false) {}

 private:
  Simulation(B backend, const ParticleSet& particles, typename Law::Params law, typename Heat::Params heat,
             SimulationConfig config, bool restoring)
      : backend_(backend), law_(law), heat_(heat), config_(config) {
    check_config();
    particles_.assign(backend_, particles, config_.density, config_.mass_scale);
    environment_temperature_ = config_.environment_temperature;
    if (config_.skin <= 0.0) {
      double rmax = 0;
      for (double r : particles.radius) rmax = r > rmax ? r : rmax;
      config_.skin = 0.25 * rmax;
    }
    refresh_properties();
    rebuild(!restoring);
    if constexpr (heat_checked)
      if (config_.check_heat_stability) check_heat_step();
  }

 public:

  // Resumes from a checkpoint taken with checkpoint() (same policies and parameters).
  Simulation(B backend, const Checkpoint<typename Law::State>& cp, typename Law::Params law,
             typename Heat::Params heat = {}, SimulationConfig config = {})
      : Simulation(backend, cp.particles, law, heat, config, /*restoring=*/true) {
    time_ = cp.time;
    steps_ = cp.steps;
    restore_contacts(cp.contacts);
  }

  Checkpoint<typename Law::State> checkpoint() const {
    Checkpoint<typename Law::State> cp;
    cp.particles = particles();
    cp.time = time_;
    cp.steps = steps_;
    for (const auto& c : contacts())
      if (c.active) cp.contacts.push_back(c);
    return cp;
  }

  // Sets the state of the listed contacts (pairs not in the current neighbour list are ignored: they
  // are farther apart than the skin, so not touching); every other pair becomes untouched.
  void restore_contacts(const std::vector<ContactRecord<typename Law::State>>& records) {
    const auto first = to_host(backend_, list_.first()), second = to_host(backend_, list_.second());
    const auto offsets = to_host(backend_, list_.offsets());
    std::vector<state_type> st(first.size());
    std::vector<unsigned char> act(first.size(), 0);
    for (const auto& c : records) {
      if (c.i < 0 || static_cast<std::size_t>(c.i) + 1 >= offsets.size()) continue;
      for (int k = offsets[c.i]; k < offsets[c.i + 1]; ++k)
        if (second[k] == c.j) {
          st[k] = c.state;
          act[k] = c.active ? 1 : 0;
        }
    }
    from_host(backend_, st, state_);
    from_host(backend_, act, active_);
  }

  // ---- running -----------------------------------------------------------------------------
  void step() {
    if (environment_) environment_temperature_ = environment_(time_);
    if constexpr (Integ::moves_particles)
      if (list_.needs_rebuild(backend_, raw(particles_.position), particles_.size())) rebuild(false);
    if constexpr (Schedule::fused) {
      fused_kernel();
    } else {
      pair_kernel();
      particle_kernel();
    }
    time_ += config_.time_step;
    ++steps_;
    if (config_.guard_interval && steps_ % config_.guard_interval == 0) guard();
  }
  void run(std::size_t steps) {
    for (std::size_t k = 0; k < steps; ++k) step();
  }

  // Furnace temperature read by the surface mechanisms: a constant, or a function of time called on
  // the host before every step.
  void set_environment_temperature(double T_env) {
    environment_ = nullptr;
    environment_temperature_ = T_env;
  }
  void set_environment(std::function<double(double)> T_env_of_time) { environment_ = std::move(T_env_of_time); }

  // ---- state ----------------------------------------------------------------------------------
  double time() const { return time_; }
  std::size_t step_count() const { return steps_; }
  double time_step() const { return config_.time_step; }
  const SimulationConfig& config() const { return config_; }
  double environment_temperature() const { return environment_temperature_; }
  const typename Law::Params& law_params() const { return law_; }
  const typename Heat::Params& heat_params() const { return heat_; }
  const B& backend() const { return backend_; }
  std::size_t size() const { return particles_.size(); }

  ParticleSet particles() const { return particles_.download(backend_); }
  // Positions, radii, temperatures and flags only (ParticleArrays::download_geometry).
  ParticleSet particle_geometry() const { return particles_.download_geometry(backend_); }
  // Backend-resident storage for observers (analysis kernels); do not resize.
  ParticleArrays<B>& arrays() { return particles_; }
  const ParticleArrays<B>& arrays() const { return particles_; }
  const list_type& neighbor_list() const { return list_; }
  const vec<state_type>& contact_states() const { return state_; }
  const vec<unsigned char>& contact_active() const { return active_; }
  std::size_t neighbor_builds() const { return list_.build_count(); }
  // Backend memory this simulation holds [B]: particles, neighbour list, contact states, the schedule's
  // buffers (not counting a backend's temporary allocations during a rebuild's sort).
  std::size_t memory_bytes() const {
    return particles_.memory_bytes() + list_.memory_bytes() +
           allocated_bytes(state_, active_, map_, pair_action_, pair_dashpot_, velocity_next_, pair_conductance_, position_next_,
                           spin_next_, temperature_next_, conductivity_next_, state_next_, active_next_);
  }

  std::vector<ContactRecord<state_type>> contacts() const {
    const auto first = to_host(backend_, list_.first()), second = to_host(backend_, list_.second());
    const auto st = to_host(backend_, state_);
    const auto act = to_host(backend_, active_);
    const auto x = to_host(backend_, particles_.position);
    const auto r = to_host(backend_, particles_.radius);
    std::vector<ContactRecord<state_type>> out(first.size());
    for (std::size_t p = 0; p < first.size(); ++p) {
      const int i = first[p], j = second[p];
      out[p] = {i, j, r[i] + r[j] - norm(x[j] - x[i]), act[p] != 0, st[p]};
    }
    return out;
  }

  // ---- diagnostics (deterministic reductions) ---------------------------------------------------
  // Kinetic energy with the mechanical masses, translation plus rotation [J].
  double kinetic_energy() const {
    const ConstParticleView p = particles_.view();
    return reduce_sum(backend_, p.size, TMS_LAMBDA(std::size_t i) {
      const double I = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
      return 0.5 * p.mass[i] * norm2(p.velocity[i]) + 0.5 * I * norm2(p.angular_velocity[i]);
    });
  }
  Vec3 linear_momentum() const {
    const ConstParticleView p = particles_.view();
    return {reduce_sum(backend_, p.size, TMS_LAMBDA(std::size_t i) { return p.mass[i] * p.velocity[i].x; }),
            reduce_sum(backend_, p.size, TMS_LAMBDA(std::size_t i) { return p.mass[i] * p.velocity[i].y; }),
            reduce_sum(backend_, p.size, TMS_LAMBDA(std::size_t i) { return p.mass[i] * p.velocity[i].z; })};
  }
  // About the origin: sum m x cross v + I w.
  Vec3 angular_momentum() const {
    return {angular_momentum_component(0), angular_momentum_component(1), angular_momentum_component(2)};
  }
  double angular_momentum_component(int c) const {
    const ConstParticleView p = particles_.view();
    return reduce_sum(backend_, p.size, TMS_LAMBDA(std::size_t i) {
      const Vec3 l = p.mass[i] * cross(p.position[i], p.velocity[i]) +
                     (0.4 * p.mass[i] * p.radius[i] * p.radius[i]) * p.angular_velocity[i];
      return c == 0 ? l.x : (c == 1 ? l.y : l.z);
    });
  }
  // Sum of m_i c_p(T_i) T_i [J] (the heat content for a constant c_p).
  double total_heat_content() const {
    const ConstParticleView p = particles_.view();
    const typename Heat::Params h = heat_;
    return reduce_sum(backend_, p.size, TMS_LAMBDA(std::size_t i) {
      return p.thermal_mass[i] * Heat::heat_capacity(h, p.temperature[i]) * p.temperature[i];
    });
  }
  // Largest stable heat step min_i C_i / sum_j G_ij [s] over the current contacts (infinite if none).
  double max_stable_heat_step() {
    if constexpr (!heat_checked) {
      return HUGE_VAL;
    } else {
      const std::size_t n = particles_.size();
      const ConstParticleView p = particles_.view();
      const PairListView l = list_.view();
      const typename Heat::Params h = heat_;
      const double dt = config_.time_step;
      const double T_env = environment_temperature_;
      pair_conductance_.resize(Heat::has_pair_mechanisms ? list_.pair_count() : 0);  // kept: no allocation per check
      double* G = raw(pair_conductance_);
      if constexpr (Heat::has_pair_mechanisms)
        parallel_for(backend_, l.pair_count, TMS_LAMBDA(std::size_t k) {
          ContactGeometry geo;
          make_geometry(p, l.first[k], l.second[k], dt, geo);
          G[k] = geo.overlap > 0 ? Heat::pair_conductance(h, geo) : 0.0;
        });
      return reduce_min(backend_, n, TMS_LAMBDA(std::size_t i) {
        (void)G;
        (void)l;
        double sum = Heat::particle_conductance(h, SurfaceContext{p.radius[i], p.temperature[i], T_env, p.flags[i]});
        if constexpr (Heat::has_pair_mechanisms) {
          for (int k = l.offsets[i]; k < l.offsets[i + 1]; ++k) sum += G[k];
          for (int k = l.reverse_offsets[i]; k < l.reverse_offsets[i + 1]; ++k) sum += G[l.reverse_pairs[k]];
        }
        const double C = p.thermal_mass[i] * Heat::heat_capacity(h, p.temperature[i]);
        return sum > 0 ? C / sum : HUGE_VAL;
      });
    }
  }

  // Geometry of pair (i, j); public so that observers compute overlaps the same way. In two parts:
  // pair_overlap (positions and radii: all that an open pair needs) and complete_geometry (the rest), so
  // that the pair passes read no velocity, spin, mass or temperature of a listed pair that does not touch.
  // These read only; they take either view so that a kernel's writing view is read in place (converting
  // it to a ConstParticleView per pair changes what GCC makes of the fused kernel's loop).
  //
  // SkipOpen (evaluate_pair: the fused pass, and the pair pass on the GPU): a pair that certainly does
  // not touch gets only its radii and overlap = -infinity, without the square root and the division
  // (a third to a half of the listed pairs lie in the skin; on the GPU these are long dependent
  // chains); distance and normal are not filled, and no caller reads them (nor the value of the
  // overlap) for an open pair. Every other pair gets the same bits as without SkipOpen, so results do
  // not change. The test d2 > s^2 (1 + 1e-12), with s = R_i + R_j as computed below and d2 = |d|^2 as
  // the square root reads it, is conservative: the computed fl(fl(s s) c), c = fl(1 + 1e-12), is at
  // least s^2 (1 - u)^2 c > s^2 (u = 2^-53, the unit roundoff; s^2 lies far above the subnormals for
  // any radius), so d2 > s^2, hence sqrt(d2) > s and, rounding being monotone and s a double, the
  // correctly rounded fl(sqrt(d2)) >= s: the overlap fl(s - distance) is <= 0 as well. A NaN d2 fails
  // the test and takes the full path.
  template <bool SkipOpen = false, bool Const>
  static TMS_HD TMS_INLINE void pair_overlap(const BasicParticleView<Const>& p, int i, int j, ContactGeometry& g) {
    const Vec3 d = p.position[j] - p.position[i];
    g.radius_i = p.radius[i];
    g.radius_j = p.radius[j];
    const double d2 = norm2(d), s = g.radius_i + g.radius_j;
    if constexpr (SkipOpen) {
      if (d2 > s * s * (1.0 + 1e-12)) {
        g.overlap = -HUGE_VAL;
        return;
      }
    }
    g.distance = std::sqrt(d2);
    g.normal = g.distance > 0 ? (1.0 / g.distance) * d : Vec3{0, 0, 1};
    g.overlap = s - g.distance;
  }
  template <bool Const>
  static TMS_HD TMS_INLINE void complete_geometry(const BasicParticleView<Const>& p, int i, int j, double dt,
                                                  ContactGeometry& g) {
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
  }
  static TMS_HD TMS_INLINE void make_geometry(const ConstParticleView& p, int i, int j, double dt,
                                              ContactGeometry& g) {
    pair_overlap(p, i, j, g);
    complete_geometry(p, i, j, dt, g);
  }

 public:  // implementation; public because nvcc's extended lambdas may not live in private members
  void check_config() const {
    auto fail = [](const char* key, double v, const char* range) {
      std::ostringstream s;
      s << "tms::Simulation: " << key << " = " << v << " is out of range; allowed: " << range;
      throw std::invalid_argument(s.str());
    };
    if (!(config_.time_step > 0) || !std::isfinite(config_.time_step)) fail("time_step", config_.time_step, "> 0 s");
    if (!(config_.density > 0) || !std::isfinite(config_.density)) fail("density", config_.density, "> 0 kg/m^3");
    if (!(config_.mass_scale > 0) || !std::isfinite(config_.mass_scale)) fail("mass_scale", config_.mass_scale, "> 0");
    if (!(config_.skin >= 0) || !std::isfinite(config_.skin)) fail("skin", config_.skin, ">= 0 m (0: automatic)");
    if (!(config_.max_step_displacement > 0)) fail("max_step_displacement", config_.max_step_displacement, "> 0");
  }

  void check_heat_step() {
    const double limit = max_stable_heat_step();
    if (config_.time_step >= limit) {
      std::ostringstream s;
      s << "tms::Simulation: time step " << config_.time_step << " s is too large for the heat equation: the "
        << "explicit temperature update (eq. 11) is stable only for dt < min_i C_i / sum_j G_ij = " << limit
        << " s at step " << steps_ << ". Use a time step below " << 0.9 * limit
        << " s (or smaller conduction scaling S_l).";
      throw InstabilityError(s.str());
    }
  }

  void refresh_properties() {
    if constexpr (Heat::enabled) {
      const ParticleView p = particles_.view();
      const typename Heat::Params h = heat_;
      parallel_for(backend_, p.size, TMS_LAMBDA(std::size_t i) { p.conductivity[i] = Heat::conductivity(h, p.temperature[i]); });
    }
  }

  void resize_pair_arrays(std::size_t np) {
    if constexpr (Schedule::fused) {
      state_next_.resize(np);
      active_next_.resize(np);
      const std::size_t n = particles_.size();  // the particles' second buffers (n never changes)
      position_next_.resize(n);
      velocity_next_.resize(n);
      spin_next_.resize(n);
      if constexpr (Heat::enabled) {
        temperature_next_.resize(n);
        conductivity_next_.resize(n);
      }
      return;
    }
    pair_action_.resize(np);
    if constexpr (implicit) pair_dashpot_.resize(np);
  }

  // Builds the list; carries contact state over by pair. At the start, every touching pair gets
  // initial_state(..., at_start = true).
  void rebuild(bool at_start) {
    const std::size_t n = particles_.size();
    list_.build(backend_, raw(particles_.position), raw(particles_.radius), n, config_.skin);
    const std::size_t np = list_.pair_count();
    vec<state_type> new_state(np);
    vec<unsigned char> new_active(np);
    state_type* ns = raw(new_state);
    unsigned char* na = raw(new_active);
    if (at_start) {
      const ConstParticleView p = particles_.view();
      const PairListView l = list_.view();
      const typename Law::Params law = law_;
      const double dt = config_.time_step;
      parallel_for(backend_, np, TMS_LAMBDA(std::size_t k) {
        ContactGeometry g;
        make_geometry(p, l.first[k], l.second[k], dt, g);
        if (g.overlap > 0) {
          ns[k] = Law::initial_state(law, g, true);
          na[k] = 1;
        } else {
          ns[k] = state_type{};
          na[k] = 0;
        }
      });
    } else {
      list_.match_previous(backend_, map_);
      const int* m = raw(map_);
      const state_type* os = raw(state_);
      const unsigned char* oa = raw(active_);
      parallel_for(backend_, np, TMS_LAMBDA(std::size_t k) {
        const int q = m[k];
        ns[k] = q >= 0 ? os[q] : state_type{};
        na[k] = q >= 0 ? oa[q] : static_cast<unsigned char>(0);
      });
    }
    state_.swap(new_state);
    active_.swap(new_active);
    resize_pair_arrays(np);
    if constexpr (heat_checked)
      if (!at_start && config_.check_heat_stability) check_heat_step();
  }

  // What one touching pair does this step, as both schedules sum it (the gather schedule stores it per
  // pair, in the two records below).
  struct PairActionExplicit {
    Vec3 force;               // on j [N] (i gets the opposite)
    Vec3 torque_direction;    // n x F_t [N]: each particle's torque is -(R - delta/2) times this
    double half_overlap = 0;  // delta / 2 [m]
    double heat = 0;          // heat flow from i to j [W]
  };
  struct PairActionImplicit : PairActionExplicit {
    double normal_damping = 0, tangential_damping = 0;  // implicit dashpot c_n, c_t [kg/s]
    Vec3 normal;                                         // n, from i to j
  };
  using PairAction = std::conditional_t<implicit, PairActionImplicit, PairActionExplicit>;
  // The gather schedule stores a pair's action in two records: the part every touching pair has (64 B,
  // one cache line) and the implicit dashpot (40 B), which only damped (sintering) pairs write and the
  // gather reads. The contact's activity flag says which: 0 open, 1 touching, 2 touching with damping.
  struct PairDashpot {
    double normal_damping = 0, tangential_damping = 0;
    Vec3 normal;
  };
  static constexpr unsigned char touching_flag = 1, damped_flag = 2;

  // Evaluates listed pair (i, j) with its state s (active: s holds a contact's history); returns false
  // when the pair does not touch (nothing acts, s is left alone).
  template <bool Const>
  static TMS_HD TMS_INLINE bool evaluate_pair(const typename Law::Params& law, const typename Heat::Params& h,
                                              const BasicParticleView<Const>& p, int i, int j, double dt, bool active,
                                              state_type& s, PairAction& a) {
    ContactGeometry g;
    pair_overlap</*SkipOpen=*/true>(p, i, j, g);
    return evaluate_overlapping(law, h, p, i, j, dt, active, s, a, g);
  }
  // The same with g's overlap part (pair_overlap, open pairs skipped or not) already filled in.
  template <bool Const>
  static TMS_HD TMS_INLINE bool evaluate_overlapping(const typename Law::Params& law, const typename Heat::Params& h,
                                                     const BasicParticleView<Const>& p, int i, int j, double dt,
                                                     bool active, state_type& s, PairAction& a, ContactGeometry& g) {
    if (!(g.overlap > 0)) return false;
    complete_geometry(p, i, j, dt, g);
    if (!active) s = Law::initial_state(law, g, false);
    const ContactForce f = Law::eval(law, g, s);
    a.force = f.force;
    a.torque_direction = cross(g.normal, f.tangential);
    a.half_overlap = 0.5 * g.overlap;
    if constexpr (Heat::has_pair_mechanisms) a.heat = Heat::pair_heat(h, g);
    if constexpr (implicit) {
      a.normal_damping = f.normal_damping;
      a.tangential_damping = f.tangential_damping;
      a.normal = g.normal;
    }
    return true;
  }

  // A particle's sums over its pairs.
  struct ParticleSums {
    Vec3 force, torque;
    double heat = 0;  // [W]
    Sym3 damping{};   // sum_j C_ij [kg/s]
    Vec3 damping_rhs; // sum_j C_ij v_j [N]
  };

  // Adds pair action a to particle `self` of radius R (is_first: self is the pair's i); `other` is the
  // pair's other particle, whose velocity the implicit dashpot reads.
  static TMS_HD TMS_INLINE void add_pair(ParticleSums& sum, bool is_first, double R, const PairAction& a,
                                         const Vec3* velocity, int other) {
    (void)velocity;
    (void)other;
    if (is_first) sum.force -= a.force;
    else sum.force += a.force;
    sum.torque -= (R - a.half_overlap) * a.torque_direction;  // (a_i n) x (-F_t) and (-a_j n) x F_t
    if constexpr (Heat::has_pair_mechanisms) {
      if (is_first) sum.heat += a.heat;
      else sum.heat -= a.heat;
    }
    if constexpr (implicit) {
      if (a.normal_damping != 0.0 || a.tangential_damping != 0.0) {  // elastic and open pairs add nothing
        const Sym3 c = Sym3::dashpot(a.normal, a.normal_damping, a.tangential_damping);
        sum.damping += c;
        sum.damping_rhs += c * velocity[other];
      }
    }
  }

  // Lane r's pair action in every lane of a particle (FusedSchedule with lanes_per_item > 1).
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
    if constexpr (Heat::has_pair_mechanisms) b.heat = lanes.broadcast(a.heat, r);
    if constexpr (implicit) {
      b.normal_damping = lanes.broadcast(a.normal_damping, r);
      b.tangential_damping = lanes.broadcast(a.tangential_damping, r);
      b.normal = broadcast_vec(lanes, a.normal, r);
    }
    return b;
  }

  // Surface heat, eq. 11, and the integrator for particle i: writes force, torque and heat flow in
  // place and returns the new position, velocity, spin, temperature and conductivity.
  struct ParticleNext {
    Vec3 x, v, w;
    double T, kappa;
  };
  static TMS_HD TMS_INLINE ParticleNext finish_particle(const ParticleView& p, int i, ParticleSums& sum,
                                                        const typename Heat::Params& h, double T_env, double dt) {
    (void)h;
    (void)T_env;
    const double R = p.radius[i];
    const unsigned fl = p.flags[i];
    ParticleNext out{p.position[i], p.velocity[i], p.angular_velocity[i], p.temperature[i], p.conductivity[i]};
    if constexpr (Heat::enabled) {
      if constexpr (Heat::has_particle_mechanisms)
        sum.heat += Heat::particle_heat(h, SurfaceContext{R, out.T, T_env, fl});
      const double T = out.T;
      out.T = T + dt * sum.heat / (p.thermal_mass[i] * Heat::heat_capacity(h, T));  // eq. 11
      out.kappa = Heat::conductivity(h, out.T);
    }
    p.force[i] = sum.force;
    p.torque[i] = sum.torque;
    p.heat_flow[i] = sum.heat;
    if (!(fl & flag::fixed)) {
      const ParticleUpdate u{dt, p.mass[i], 0.4 * p.mass[i] * R * R, sum.force, sum.torque, sum.damping,
                             sum.damping_rhs};
      Integ::template advance<implicit>(u, out.x, out.v, out.w);
    }
    return out;
  }

  // GatherSchedule, pass 1: every listed pair once; results stored per pair.
  void pair_kernel() {
    const ConstParticleView p = particles_.view();
    const PairListView l = list_.view();
    const typename Law::Params law = law_;
    const typename Heat::Params h = heat_;
    const double dt = config_.time_step;
    state_type* st = raw(state_);
    unsigned char* act = raw(active_);
    PairActionExplicit* out = raw(pair_action_);
    PairDashpot* out_dashpot = implicit ? raw(pair_dashpot_) : nullptr;
    constexpr std::size_t block = pair_block_v<B>;
    if constexpr (block > 1) {
      // Host backends: a block of pairs at a time, first every pair's distance, normal and overlap (short
      // independent chains of square root and division that overlap in the core, and all that an open
      // pair costs), then the touching pairs of the block. The same operations per pair as below. Every
      // pair in full here, not SkipOpen: its branch, taken by a third of the pairs at random, cost this
      // loop more than the square roots and divisions it saves (the pair pass about 25 % slower on the
      // 100k bed, 1 and 2 threads).
      const std::size_t np = l.pair_count;
      parallel_for_balanced(backend_, pair_balance_, (np + block - 1) / block, TMS_LAMBDA(std::size_t b) {
        const std::size_t k0 = b * block, m = np - k0 < block ? np - k0 : block;
        BlockOverlap near[block];
        for (std::size_t q = 0; q < m; ++q) {
          ContactGeometry g;
          pair_overlap(p, l.first[k0 + q], l.second[k0 + q], g);
          near[q] = {g.normal, g.distance, g.radius_i, g.radius_j, g.overlap};
        }
        for (std::size_t q = 0; q < m; ++q) {
          const std::size_t k = k0 + q;
          ContactGeometry g;
          g.normal = near[q].normal;
          g.distance = near[q].distance;
          g.radius_i = near[q].radius_i;
          g.radius_j = near[q].radius_j;
          g.overlap = near[q].overlap;
          PairAction a;
          state_type s = st[k];
          const bool touching = evaluate_overlapping(law, h, p, l.first[k], l.second[k], dt, act[k] != 0, s, a, g);
          store_pair(k, touching, s, a, st, act, out, out_dashpot);
        }
      }, typename Schedule::launch{}, block);
    } else {
      parallel_for_balanced(backend_, pair_balance_, l.pair_count, TMS_LAMBDA(std::size_t k) {
        PairAction a;
        state_type s = st[k];
        const bool touching = evaluate_pair(law, h, p, l.first[k], l.second[k], dt, act[k] != 0, s, a);
        store_pair(k, touching, s, a, st, act, out, out_dashpot);
      }, typename Schedule::launch{});
    }
  }
  // pair_kernel's blocks: pair_overlap's results.
  struct BlockOverlap {
    Vec3 normal;
    double distance, radius_i, radius_j, overlap;
  };
  // Stores pair k's new state and action (GatherSchedule) and its flag: 0 open, touching, damped.
  static TMS_HD TMS_INLINE void store_pair(std::size_t k, bool touching, const state_type& s, const PairAction& a,
                                           state_type* st, unsigned char* act, PairActionExplicit* out,
                                           PairDashpot* out_dashpot) {
    (void)out_dashpot;
    unsigned char flag = 0;
    if (touching) {
      st[k] = s;
      out[k] = a;  // the common part
      flag = touching_flag;
      if constexpr (implicit)
        if (a.normal_damping != 0.0 || a.tangential_damping != 0.0) {  // elastic pairs add no dashpot
          out_dashpot[k] = {a.normal_damping, a.tangential_damping, a.normal};
          flag = damped_flag;
        }
    }
    act[k] = flag;
  }

  // A touching pair's stored action (GatherSchedule): its common record, and its dashpot where it has one.
  static TMS_HD TMS_INLINE PairAction load_action(const PairActionExplicit* stored, const PairDashpot* dashpot,
                                                  const unsigned char* flag, int k) {
    PairAction a;
    static_cast<PairActionExplicit&>(a) = stored[k];
    if constexpr (implicit) {
      if (flag[k] == damped_flag) {
        const PairDashpot d = dashpot[k];
        a.normal_damping = d.normal_damping;
        a.tangential_damping = d.tangential_damping;
        a.normal = d.normal;
      }
    } else {
      (void)dashpot;
      (void)flag;
    }
    return a;
  }

  // GatherSchedule, pass 2: every particle gathers its stored pair results and is integrated.
  void particle_kernel() {
    const ParticleView p = particles_.view();
    const PairListView l = list_.view();
    const typename Heat::Params h = heat_;
    const double dt = config_.time_step;
    const Vec3 gravity = config_.gravity;
    const double T_env = environment_temperature_;
    const PairActionExplicit* stored = raw(pair_action_);
    const PairDashpot* stored_dashpot = implicit ? raw(pair_dashpot_) : nullptr;
    const unsigned char* touching = raw(active_);  // set by pair_kernel this step: open pairs add nothing
    // Implicit damping reads the neighbours' old velocities, so the new ones go to a second array.
    if constexpr (implicit) velocity_next_.resize(p.size);
    Vec3* v_next = implicit ? raw(velocity_next_) : nullptr;
    parallel_for_balanced(backend_, particle_balance_, p.size, TMS_LAMBDA(std::size_t ii) {
      (void)v_next;  // nvcc: capture before use inside if constexpr
      const int i = static_cast<int>(ii);
      const double R = p.radius[i];
      ParticleSums sum;
      sum.force = p.mass[i] * gravity;
      for (int k = l.offsets[i]; k < l.offsets[i + 1]; ++k)  // i is `first`: receives the opposite
        if (touching[k]) add_pair(sum, true, R, load_action(stored, stored_dashpot, touching, k), p.velocity, l.second[k]);
      for (int r = l.reverse_offsets[i]; r < l.reverse_offsets[i + 1]; ++r) {  // i is `second`
        const int k = l.reverse_pairs[r];
        if (touching[k]) add_pair(sum, false, R, load_action(stored, stored_dashpot, touching, k), p.velocity, l.first[k]);
      }
      const ParticleNext nx = finish_particle(p, i, sum, h, T_env, dt);
      p.position[i] = nx.x;
      p.angular_velocity[i] = nx.w;
      if constexpr (implicit) v_next[i] = nx.v;
      else p.velocity[i] = nx.v;
      if constexpr (Heat::enabled) {
        p.temperature[i] = nx.T;
        p.conductivity[i] = nx.kappa;
      }
    }, typename Schedule::launch{});
    if constexpr (implicit) particles_.velocity.swap(velocity_next_);
  }

  // FusedSchedule: one pass over particles. Particle i walks its row (i is `first`, and the owner that
  // writes the pair's new state) and then its transposed row (i is `second`), evaluating each pair from
  // the old state; the new particle state goes to second buffers, swapped in afterwards, because the
  // neighbours read the old one.
  void fused_kernel() {
    const std::size_t n = particles_.size();
    const ParticleView p = particles_.view();
    const PairListView l = list_.view();
    const typename Law::Params law = law_;
    const typename Heat::Params h = heat_;
    const double dt = config_.time_step;
    const Vec3 gravity = config_.gravity;
    const double T_env = environment_temperature_;
    const state_type* st = raw(state_);
    const unsigned char* act = raw(active_);
    state_type* st_next = raw(state_next_);
    unsigned char* act_next = raw(active_next_);
    Vec3* x_next = raw(position_next_);
    Vec3* v_next = raw(velocity_next_);
    Vec3* w_next = raw(spin_next_);
    double* T_next = Heat::enabled ? raw(temperature_next_) : nullptr;
    double* kappa_next = Heat::enabled ? raw(conductivity_next_) : nullptr;
    using Lanes = lanes_t<B, typename Schedule::launch>;
    parallel_for_lanes(backend_, n, TMS_LAMBDA(std::size_t ii, Lanes lanes) {
      (void)T_next;  // nvcc: capture before use inside if constexpr
      (void)kappa_next;
      const int i = static_cast<int>(ii);
      const double R = p.radius[i];
      ParticleSums sum;
      sum.force = p.mass[i] * gravity;
      const int row = l.offsets[i], own = l.offsets[i + 1] - row;
      const int rrow = l.reverse_offsets[i], total = own + (l.reverse_offsets[i + 1] - rrow);
      // One loop and one copy of the pair code for both rows, so both sides of a pair are evaluated
      // by identical instructions (exactly opposite forces). With several lanes per particle, the
      // lanes evaluate `lanes` consecutive pairs at a time and then every lane adds their actions in
      // list order: the same sums, in the same order, as with one lane (so results do not depend on
      // how many listed pairs do not touch, i.e. on when the list was built).
      for (int base = 0; base < total; base += static_cast<int>(lanes.size)) {
        const int t = base + static_cast<int>(lanes.rank());
        PairAction a;
        bool touching = false, is_first = false;
        int other = 0;
        if (t < total) {
          is_first = t < own;
          const int k = is_first ? row + t : l.reverse_pairs[rrow + t - own];
          const int a_i = l.first[k], a_j = l.second[k];
          state_type s = st[k];
          touching = evaluate_pair(law, h, p, a_i, a_j, dt, act[k] != 0, s, a);
          if (is_first) {
            st_next[k] = s;
            act_next[k] = touching ? touching_flag : 0;
          }
          other = is_first ? a_j : a_i;
        }
        if constexpr (Lanes::size == 1) {
          if (touching) add_pair(sum, is_first, R, a, p.velocity, other);
        } else {
          for (unsigned r = 0; r < Lanes::size; ++r)
            if (lanes.broadcast(touching, r))
              add_pair(sum, lanes.broadcast(is_first, r), R, broadcast_action(lanes, a, r), p.velocity,
                       lanes.broadcast(other, r));
        }
      }
      if (lanes.rank() != 0) return;
      const ParticleNext nx = finish_particle(p, i, sum, h, T_env, dt);
      x_next[i] = nx.x;
      v_next[i] = nx.v;
      w_next[i] = nx.w;
      if constexpr (Heat::enabled) {
        T_next[i] = nx.T;
        kappa_next[i] = nx.kappa;
      }
    }, typename Schedule::launch{});
    particles_.position.swap(position_next_);
    particles_.velocity.swap(velocity_next_);
    particles_.angular_velocity.swap(spin_next_);
    if constexpr (Heat::enabled) {
      particles_.temperature.swap(temperature_next_);
      particles_.conductivity.swap(conductivity_next_);
    }
    state_.swap(state_next_);
    active_.swap(active_next_);
  }

  // Stops the run on NaN/Inf or on a particle that moves more than max_step_displacement radii per step,
  // and re-checks the heat step limit (c_p, kappa and the necks change it as the run goes).
  void guard() {
    if constexpr (heat_checked)
      if (config_.check_heat_stability) check_heat_step();
    const ConstParticleView p = particles_.view();
    const double dt = config_.time_step;
    const double worst = reduce_max(backend_, p.size, TMS_LAMBDA(std::size_t i) -> double {
      const Vec3 x = p.position[i], v = p.velocity[i], w = p.angular_velocity[i];
      const double s = x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z + p.temperature[i];
      if (!(s - s == 0.0)) return HUGE_VAL;  // NaN or Inf somewhere
      return std::sqrt(norm2(v)) * dt / p.radius[i];
    });
    if (worst <= config_.max_step_displacement) return;
    const ParticleSet host = particles();
    std::size_t bad = 0;
    double bad_value = -1;
    bool non_finite = false;
    for (std::size_t i = 0; i < host.size(); ++i) {
      const Vec3 x = host.position[i], v = host.velocity[i], w = host.angular_velocity[i];
      const double s = x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z + host.temperature[i];
      if (!std::isfinite(s)) {
        bad = i;
        non_finite = true;
        break;
      }
      const double d = norm(v) * dt / host.radius[i];
      if (d > bad_value) {
        bad_value = d;
        bad = i;
      }
    }
    std::ostringstream msg;
    msg << "tms::Simulation: numerically unstable at step " << steps_ << " (t = " << time_ << " s): ";
    if (non_finite)
      msg << "particle " << bad << " has a NaN or infinite position, velocity or temperature. Likely cause: "
          << "a time step too large for the contact stiffness or the heat equation, or an invalid input.";
    else
      msg << "kinetic-energy blow-up: particle " << bad << " moves " << bad_value
          << " radii per step (limit " << config_.max_step_displacement << "). Likely cause: the time step "
          << dt << " s is too large for the contact stiffness (keep dt below ~1/20 of the Hertz contact "
          << "period, or raise the mass scale S_m).";
    throw InstabilityError(msg.str());
  }

 private:
  B backend_;
  typename Law::Params law_;
  typename Heat::Params heat_;
  SimulationConfig config_;
  ParticleArrays<B> particles_;
  list_type list_;
  vec<state_type> state_;
  vec<unsigned char> active_;
  vec<int> map_;
  vec<PairActionExplicit> pair_action_;  // GatherSchedule: each touching pair's action of this step
  vec<PairDashpot> pair_dashpot_;         // ... and its implicit dashpot, for damped pairs
  vec<double> pair_conductance_;  // max_stable_heat_step's G_ij
  LoopBalance pair_balance_, particle_balance_;  // GatherSchedule: the host threads' split of each pass
  vec<Vec3> velocity_next_;
  // FusedSchedule's second buffers (the new particle and contact state of a step)
  vec<Vec3> position_next_, spin_next_;
  vec<double> temperature_next_, conductivity_next_;
  vec<state_type> state_next_;
  vec<unsigned char> active_next_;
  double time_ = 0.0, environment_temperature_ = 298.15;
  std::size_t steps_ = 0;
  std::function<double(double)> environment_;
};

}  // namespace tms
