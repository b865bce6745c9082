// tms/core/simulation.hpp: Simulation<Backend, Policies...>, which keeps a run's state and runs its
// steps: any composition of a contact law, a heat model, an integrator, a neighbour search, a step
// schedule, a particle storage, a materials policy and walls, named in any order (tms/core/policies.hpp).
// HOOMD-blue's PotentialPair<Evaluator> is the model.
//
// One step, all on the backend:
//   1. (when the largest displacement exceeds skin/2) rebuild the half Verlet list and carry every
//      contact's state over, keyed by the pair (tms/core/contact_store.hpp);
//   2. the schedule (tms/schedule/) runs the pairs' and the particles' physics (tms/core/step_physics.hpp):
//      geometry, contact law and pair heat per pair; sums in a fixed order (no atomics: bit-identical
//      runs), surface heat and integration per particle;
//   3. with heat on its own clock (tms::HeatSubsteps), the temperatures' sub-steps (tms/core/heat_substeps.hpp);
//   4. with walls (tms/walls/), the walls' reports and the moving walls' advance (tms/walls/wall_system.hpp);
//   5. every guard_interval steps, the guard (tms/core/guard.hpp) and the heat step limit
//      (tms/core/heat_stability.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tms/concepts.hpp"
#include "tms/core/checkpoint.hpp"
#include "tms/core/contact_store.hpp"
#include "tms/core/diagnostics.hpp"
#include "tms/core/guard.hpp"
#include "tms/core/heat_stability.hpp"
#include "tms/core/heat_substeps.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/policies.hpp"
#include "tms/core/simulation_config.hpp"
#include "tms/core/step_hooks.hpp"
#include "tms/core/step_profile.hpp"
#include "tms/core/step_physics.hpp"
#include "tms/schedule/fused.hpp"
#include "tms/schedule/gather.hpp"
#include "tms/walls/wall_system.hpp"

namespace tms {

template <class B, class... Policies>
class Simulation {
  static_assert(Backend<B>, "a backend must name its storage (template <class T> using vector), a name, and provide "
                            "the algorithms listed in tms/concepts.hpp (parallel_for, reduce_sum, ..., fence)");
  using policies = SimulationPolicies<B, Policies...>;

 public:
  using backend_type = B;
  using law_type = typename policies::law;
  using heat_type = typename policies::heat;
  using integrator_type = typename policies::integrator;
  using search_type = typename policies::search;
  using schedule_type = typename policies::schedule;
  using storage_type = typename policies::storage;
  using materials_type = typename policies::materials;
  using heat_integration_type = typename policies::heat_integration;
  using walls_type = typename policies::walls;
  using physics_type =
      StepPhysics<law_type, heat_type, integrator_type, materials_type, heat_integration_type, walls_type>;
  using state_type = typename law_type::State;
  using list_type = typename search_type::template list<B>;
  using arrays_type = ParticleArrays<B, storage_type>;
  using engine_type = typename schedule_type::template engine<physics_type, B, storage_type>;
  using contacts_type = ContactStore<B, physics_type>;
  using constants_type = typename physics_type::Constants;
  static constexpr int materials = materials_type::count;
  using law_table_type = PairTable<typename law_type::Params, materials>;
  using wall_system_type = WallSystem<B, physics_type, storage_type>;
  using wall_set_type = typename walls_type::set_type;  // tms::WallSet<...>: the walls a run starts with
  static constexpr bool has_walls = walls_type::enabled;
  template <class T>
  using vec = typename B::template vector<T>;
  static constexpr bool implicit = physics_type::implicit;
  static constexpr bool heat_checked = physics_type::heat_checked;
  // Heat on its own clock (tms::HeatSubsteps): the temperatures are sub-stepped after the step's pass.
  static constexpr bool heat_substepped = heat_type::enabled && !physics_type::heat_in_pass;
  static_assert(!heat_substepped || heat_type::pair_mechanisms_have_conductance,
                "tms::HeatSubsteps integrates pair mechanisms through their conductance: every pair mechanism must "
                "provide conductance(Params, ContactGeometry), with heat_into_i = conductance x (T_j - T_i)");

  // law: the law's parameters, one for every pair of materials or a table of them (tms/core/materials.hpp).
  // walls: with a Walls policy, the walls at the start (tms/walls/walls.hpp).
  Simulation(B backend, const ParticleSet& particles, law_table_type law, typename heat_type::Params heat = {},
             SimulationConfig config = {}, const wall_set_type& walls = {})
      : Simulation(backend, particles, std::move(law), heat, std::move(config), walls, false) {}

  // Resumes from a checkpoint taken with checkpoint() (same policies and parameters, the same walls
  // as the run started with).
  Simulation(B backend, const Checkpoint<state_type>& cp, law_table_type law, typename heat_type::Params heat = {},
             SimulationConfig config = {}, const wall_set_type& walls = {})
      : Simulation(backend, cp.particles, std::move(law), heat, std::move(config), walls, /*restoring=*/true) {
    time_ = cp.time;
    steps_ = cp.steps;
    restore_contacts(cp.contacts);
    if constexpr (has_walls) walls_.restore(cp.wall_contacts, cp.walls, constants_);
  }

  Checkpoint<state_type> checkpoint() const {
    Checkpoint<state_type> cp;
    cp.particles = particles();
    cp.time = time_;
    cp.steps = steps_;
    for (const auto& c : contacts())
      if (c.active) cp.contacts.push_back(c);
    if constexpr (has_walls) {
      cp.wall_contacts = walls_.contact_records();
      cp.walls = walls_.motion_records();
    }
    return cp;
  }

  // Sets the state of the listed contacts (pairs not in the current neighbour list are ignored: they
  // are farther apart than the skin, so not touching); every other pair becomes untouched.
  void restore_contacts(const std::vector<ContactRecord<state_type>>& records) { contacts_.restore(backend_, list_, records); }

  // ---- running -----------------------------------------------------------------------------
  void step() { step(LocalStep{}); }
  // One step whose whole-system parts (the heat limit, the walls' sums) go through `hooks`
  // (tms/core/step_hooks.hpp; tms/distributed/ passes its own).
  template <class Hooks>
  void step(Hooks&& hooks) {
    if (environment_) environment_temperature_ = environment_(time_);
    constants_.environment_temperature = environment_temperature_;
    const bool sampled = config_.profile_interval && steps_ % config_.profile_interval == 0;
    detail::StopWatch<B> watch(backend_, sampled);
    if constexpr (integrator_type::moves_particles)
      if (list_.needs_rebuild(backend_, raw(particles_.position), particles_.size())) rebuild(false);
    watch.lap(profile_.list);
    if constexpr (has_walls) walls_.before_step(constants_);
    engine_.step(backend_, particles_, contacts_, list_.view(), constants_);
    watch.lap(profile_.pass);
    if constexpr (heat_substepped)
      substepper_.run(backend_, particles_, list_.view(), raw(contacts_.conductance), constants_, steps_, time_, hooks);
    watch.lap(profile_.heat);
    if constexpr (has_walls) {  // the walls' reports (their heat flow: the sub-steps' mean) and motion
      walls_.after_step(particles_.view(), constants_, config_.time_step, hooks);
      watch.lap(profile_.pass);
    }
    profile_.samples += sampled;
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
  const typename law_type::Params& law_params() const { return law_.entries[0]; }  // the pair (0, 0)'s
  const law_table_type& law_table() const { return law_; }
  const typename heat_type::Params& heat_params() const { return constants_.heat; }
  // What the step's kernels read besides the particles and contacts (for observers and schedules).
  const constants_type& constants() const { return constants_; }
  const B& backend() const { return backend_; }
  std::size_t size() const { return particles_.size(); }
  // The largest gap across which a law or heat mechanism acts [m] (0: touching pairs only).
  double interaction_reach() const { return constants_.reach(); }

  ParticleSet particles() const { return particles_.download(backend_); }
  // Positions, radii, temperatures and flags only (ParticleArrays::download_geometry).
  ParticleSet particle_geometry() const { return particles_.download_geometry(backend_); }
  // Backend-resident storage for observers (analysis kernels); do not resize.
  arrays_type& arrays() { return particles_; }
  const arrays_type& arrays() const { return particles_; }
  const list_type& neighbor_list() const { return list_; }
  const vec<state_type>& contact_states() const { return contacts_.state; }
  // Per listed pair: nonzero where something acts; contact_live(flag): the law's state is live.
  const vec<unsigned char>& contact_active() const { return contacts_.flag; }
  static TMS_HD TMS_INLINE bool contact_live(unsigned char flag) { return physics_type::is_live(flag); }
  std::size_t neighbor_builds() const { return list_.build_count(); }
  engine_type& engine() { return engine_; }
  // The walls (tms/walls/wall_system.hpp): their reports, where they are, their velocity or pressure.
  wall_system_type& walls() { return walls_; }
  const wall_system_type& walls() const { return walls_; }
  // Heat on its own clock: the sub-steps taken (the last step's, the most, the mean) and the last limit.
  const HeatSubstepStats& heat_substeps() const { return substepper_.stats(); }
  void restore_heat_substeps(const HeatSubstepStats& s) { substepper_.restore_stats(s); }  // continues counts
  // The sampled steps' parts (config.profile_interval).
  const StepProfile& profile() const { return profile_; }
  // Backend memory this simulation holds [B]: particles, neighbour list, contact states, the schedule's
  // buffers (not counting a backend's temporary allocations during a rebuild's sort).
  std::size_t memory_bytes() const {
    return particles_.memory_bytes() + list_.memory_bytes() + contacts_.memory_bytes() + engine_.memory_bytes() +
           walls_.memory_bytes() + substepper_.memory_bytes() + allocated_bytes(pair_conductance_, law_device_);
  }

  std::vector<ContactRecord<state_type>> contacts() const {
    return contacts_.records(backend_, list_, to_host(backend_, particles_.position), to_host(backend_, particles_.radius));
  }

  // ---- diagnostics (deterministic reductions, tms/core/diagnostics.hpp) ------------------------
  double kinetic_energy() const { return tms::kinetic_energy(backend_, particles_.view()); }
  Vec3 linear_momentum() const { return tms::linear_momentum(backend_, particles_.view()); }
  Vec3 angular_momentum() const { return tms::angular_momentum(backend_, particles_.view()); }
  double angular_momentum_component(int c) const { return tms::angular_momentum_component(backend_, particles_.view(), c); }
  double total_heat_content() const { return tms::total_heat_content<physics_type>(backend_, particles_.view(), constants_); }
  // Largest stable heat step min_i C_i / sum_j G_ij [s] over the current contacts (infinite if none).
  double max_stable_heat_step() {
    return tms::max_stable_heat_step<physics_type>(backend_, particles_.view(), list_.view(), constants_, pair_conductance_);
  }

  // The schedule's passes by name, for benchmarks (the gather schedule's two, the fused one's one).
  void pair_kernel() { engine_.pair_pass(backend_, particles_, contacts_, list_.view(), constants_); }
  void particle_kernel() { engine_.particle_pass(backend_, particles_, contacts_, list_.view(), constants_); }
  void fused_kernel() { engine_.pass(backend_, particles_, contacts_, list_.view(), constants_); }

  // Stops the run on NaN/Inf or on a particle that moves more than max_step_displacement radii per step,
  // and re-checks the heat step limit (c_p, kappa and the necks change it as the run goes).
  void guard() {
    if constexpr (heat_checked && !heat_substepped)
      if (config_.check_heat_stability) check_heat_step();
    if (largest_step_displacement(backend_, particles_.view(), config_.time_step) <= config_.max_step_displacement) return;
    report_instability(particles(), config_.time_step, config_.max_step_displacement, steps_, time_);
  }

 private:
  Simulation(B backend, const ParticleSet& particles, law_table_type law, typename heat_type::Params heat,
             SimulationConfig config, const wall_set_type& walls, bool restoring)
      : backend_(backend), law_(std::move(law)), config_(std::move(config)) {
    double rmax = 0;
    for (double r : particles.radius) rmax = r > rmax ? r : rmax;
    validate(config_, rmax);
    check_parameters(heat, particles);
    particles_.assign(backend_, particles, densities(), config_.mass_scale);
    environment_temperature_ = config_.environment_temperature;
    if (config_.skin <= 0.0) config_.skin = 0.25 * rmax;
    set_constants(heat);
    refresh_properties();
    if constexpr (has_walls) {
      walls_.assign(backend_, walls, particles_.size(), materials);
      walls_.start(particles_.view(), constants_, !restoring);
    } else {
      (void)walls;
    }
    if constexpr (heat_substepped) substepper_.resize(particles_.size());
    rebuild(!restoring);
    if constexpr (heat_checked)
      if (config_.check_heat_stability) check_heat_step();
  }

 public:  // implementation; public because nvcc's extended lambdas may not live in private members
  void check_parameters(const typename heat_type::Params& heat, const ParticleSet& particles) const {
    for (const auto& p : law_.entries)
      if constexpr (requires { validate(p); }) validate(p);
    if constexpr (requires { heat_type::check_parameters(heat); }) heat_type::check_parameters(heat);
    const int most = std::min(materials, heat_type::property_materials() > 1 ? heat_type::property_materials() : materials);
    for (std::size_t i = 0; i < particles.material.size(); ++i)
      if (particles.material[i] < 0 || particles.material[i] >= most)
        throw std::invalid_argument("tms::Simulation: particle " + std::to_string(i) + " has material " +
                                    std::to_string(particles.material[i]) + "; allowed: 0 to " + std::to_string(most - 1) +
                                    " (the Simulation's materials policy and heat properties describe " +
                                    std::to_string(most) + ")");
    if (!config_.material_densities.empty() && config_.material_densities.size() < static_cast<std::size_t>(materials))
      throw std::invalid_argument("tms::Simulation: material_densities has " + std::to_string(config_.material_densities.size()) +
                                  " entries; allowed: none or one per material (" + std::to_string(materials) + ")");
  }
  std::vector<double> densities() const {
    if (config_.material_densities.empty()) return {config_.density};
    return config_.material_densities;
  }

  // The step's constants: the law's parameters (by value for one material, a backend table for
  // several), the heat model's, dt, gravity and the interaction ranges.
  void set_constants(const typename heat_type::Params& heat) {
    constants_.heat = heat;
    constants_.dt = config_.time_step;
    constants_.gravity = config_.gravity;
    constants_.environment_temperature = environment_temperature_;
    if constexpr (materials == 1) {
      constants_.law.only = law_.entries[0];
    } else {
      from_host(backend_, std::vector<typename law_type::Params>(std::begin(law_.entries), std::end(law_.entries)), law_device_);
      constants_.law.table = raw(law_device_);
    }
    if constexpr (physics_type::law_gapped) {
      double r = 0;
      for (const auto& p : law_.entries) r = std::max(r, static_cast<double>(law_type::interaction_range(p)));
      constants_.law_range = r;
    }
    constants_.heat_range = heat_type::pair_range(heat);
    const double reach = constants_.reach();
    if (!(reach >= 0) || !std::isfinite(reach))
      throw std::invalid_argument("tms::Simulation: an interaction range is " + std::to_string(reach) +
                                  "; allowed: finite and >= 0 m");
  }

  // The explicit update: dt below the limit. Heat on its own clock: the sub-steps it needs within the
  // policy's bound (the first step's count; every step checks its own).
  void check_heat_step() { check_heat_step(max_stable_heat_step()); }
  // The same check against a given limit [s] (tms/distributed/: the limit reduced over every rank).
  void check_heat_step(double limit) {
    if constexpr (heat_substepped) {
      if (limit > 0 && !(config_.time_step <= heat_integration_type::max_substeps * heat_integration_type::safety * limit))
        throw HeatStepError("tms::Simulation: the heat equation needs " +
                               std::to_string(config_.time_step / (heat_integration_type::safety * limit)) +
                               " sub-steps of the step dt = " + std::to_string(config_.time_step) + " s (its stability limit " +
                               "min_i C_i / sum_j G_ij is " + std::to_string(limit) + " s), more than the " +
                               std::to_string(heat_integration_type::max_substeps) + " allowed: use a smaller time step" +
                               heat_step_advice() + ".", steps_, time_, config_.time_step, limit);
      if (limit > 0) return;
    }
    if (!(limit > 0)) {
      std::ostringstream s;
      s << "tms::Simulation: the heat equation has no positive stable time step at step " << steps_ << " (min_i C_i / "
        << "sum_j G_ij = " << limit << " s): some particle's heat capacity or conductance is not positive. Likely "
        << "cause: a temperature outside the range where the material's correlations hold (c_p of the alumina "
        << "correlation turns negative below about 110 K), or an invalid material property.";
      throw InstabilityError(s.str());
    }
    if (config_.time_step >= limit) {
      std::ostringstream s;
      s << "tms::Simulation: time step " << config_.time_step << " s is too large for the heat equation: the "
        << "explicit temperature update (eq. 11) is stable only for dt < min_i C_i / sum_j G_ij = " << limit
        << " s at step " << steps_ << ". Use a time step below " << 0.9 * limit << " s" << heat_step_advice() << ".";
      throw HeatStepError(s.str(), steps_, time_, config_.time_step, limit);
    }
  }
  // What else lowers the limit: the conduction scaling where the contacts bind, the surface terms
  // where they do (the limit without the surface terms close to the whole one: the contacts bind).
  std::string heat_step_advice() {
    if constexpr (!heat_type::has_pair_mechanisms) {
      return " (or smaller surface terms: the area scaling S_a)";
    } else if constexpr (!heat_type::has_particle_mechanisms) {
      return " (or a smaller conduction scaling S_l)";
    } else {
      const double all = max_stable_heat_step();
      const double pairs = tms::max_stable_heat_step<physics_type>(backend_, particles_.view(), list_.view(), constants_,
                                                                   pair_conductance_, /*with_surface=*/false);
      return pairs <= 1.5 * all ? " (or a smaller conduction scaling S_l: conduction through the contacts binds)"
                                : " (or smaller surface terms, the area scaling S_a: radiation and convection bind)";
    }
  }

  void refresh_properties() {
    if constexpr (heat_type::enabled) {
      const typename arrays_type::view_type p = particles_.view();
      const constants_type c = constants_;
      parallel_for(backend_, p.size, TMS_LAMBDA(std::size_t i) {
        p.conductivity[i] = heat_type::conductivity(c.heat, physics_type::material_of(p, static_cast<int>(i)), p.temperature[i]);
      });
    }
  }

  // Builds the list; carries contact state over by pair. At the start, every touching pair gets
  // initial_state(..., at_start = true).
  void rebuild(bool at_start) {
    const std::size_t n = particles_.size();
    list_.build(backend_, raw(particles_.position), raw(particles_.radius), n, config_.skin, constants_.reach());
    if (at_start) contacts_.start(backend_, list_, particles_.view(), constants_);
    else contacts_.carry_over(backend_, list_);
    engine_.resize(n, list_.pair_count());
    if constexpr (physics_type::stores_conductance) contacts_.conductance.resize(list_.pair_count());
    if constexpr (heat_checked && !heat_substepped)
      if (!at_start && config_.check_heat_stability) check_heat_step();
  }

 private:
  B backend_;
  law_table_type law_;
  SimulationConfig config_;
  constants_type constants_;
  arrays_type particles_;
  list_type list_;
  contacts_type contacts_;
  engine_type engine_;
  wall_system_type walls_;
  HeatSubstepper<physics_type, B, storage_type> substepper_;
  StepProfile profile_;
  vec<double> pair_conductance_;               // max_stable_heat_step's G_ij
  vec<typename law_type::Params> law_device_;  // the law table on the backend (several materials)
  double time_ = 0.0, environment_temperature_ = 298.15;
  std::size_t steps_ = 0;
  std::function<double(double)> environment_;
};

}  // namespace tms
