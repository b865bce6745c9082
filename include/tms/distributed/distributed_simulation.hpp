// tms/distributed/distributed_simulation.hpp: a Simulation spread over the ranks of an MPI
// communicator, giving the same bits as one rank (and as a plain tms::Simulation) on any number of ranks
// (docs/distributed.md says how and why).
//
// A policy over the backend, not a second solver: each rank runs an ordinary tms::Simulation<B,
// Policies...> over the particles its slab owns plus ghosts (tms/distributed/slab_decomposition.hpp),
// sorted by global id (a particle's index in the starting ParticleSet), so that every owned particle
// meets its partners in the one-rank order with the owners' values. One step: (when some particle has
// moved half the skin) a migration (tms/distributed/migration.hpp: new balanced slabs, each particle, live
// contact and wall contact sent to the ranks that hold it, each rank's Simulation rebuilt as from a
// checkpoint); the local step, whose whole-system parts go through the hooks of step_exchange.hpp (the
// heat sub-step limit, the ghosts' temperatures between sub-steps, the walls' sums); the ghost refresh
// (ghost_exchange.hpp); one reduction (did a rank fail, must the list be rebuilt). Observables run on
// rank 0 over the gathered particles (gathered_system.hpp): the one-rank code over the one-rank data.
// Any backend: a CUDA rank (one GPU per rank: tms::select_cuda_device, tms/backend/cuda_device.hpp) packs
// on its GPU and stages every message through the host (MPI need not be CUDA-aware).
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tms/core/checkpoint.hpp"
#include "tms/core/diagnostics.hpp"
#include "tms/core/guard.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/simulation.hpp"
#include "tms/core/simulation_config.hpp"
#include "tms/distributed/communicator.hpp"
#include "tms/distributed/gathered_system.hpp"
#include "tms/distributed/migration.hpp"
#include "tms/distributed/ghost_exchange.hpp"
#include "tms/distributed/particle_records.hpp"
#include "tms/distributed/slab_decomposition.hpp"
#include "tms/distributed/step_exchange.hpp"

namespace tms::distributed {

// How the slabs' cuts are placed at each redistribution. Either way the results are the same bits: only
// the speed differs.
enum class Balance {
  particles,  // each rank owns about the same number of particles (the same cuts on every run)
  // each rank about the same compute time: the particles of rank r weigh its measured compute time per
  // owned particle since the last redistribution (its step time less its time inside MPI calls), so the
  // cuts move from the ranks that kept the others waiting; the first decomposition is by count. The cuts
  // depend on the machine's timings, the results do not.
  measured_cost,
};

struct DistributedOptions {
  int axis = -1;  // the slabs' axis (0: x, 1: y, 2: z); -1: the longest extent of the starting sample
  Balance balance = Balance::particles;
};

// What the decomposition has done (this rank's part).
struct DistributionStats {
  std::size_t redistributions = 0;       // decompositions made, the first included
  std::size_t arrived = 0;               // particles this rank took over from another rank, in all
  std::size_t owned = 0, ghosts = 0;     // now
  std::size_t ghost_bytes_per_step = 0;  // what one ghost refresh sends from this rank [B]
  // Balance::measured_cost: this rank's compute time over the steps before the last redistribution [s]
  // and the weight per owned particle it gave (1: by count).
  double measured_compute = 0;
  long long cost_weight = 1;
  double compute_since = 0;  // this rank's compute time since the last redistribution [s]
};

template <class B, class... Policies>
class DistributedSimulation {
 public:
  using simulation_type = Simulation<B, Policies...>;
  using state_type = typename simulation_type::state_type;
  using law_table_type = typename simulation_type::law_table_type;
  using heat_params = typename simulation_type::heat_type::Params;
  using storage_type = typename simulation_type::storage_type;
  using physics_type = typename simulation_type::physics_type;
  using constants_type = typename simulation_type::constants_type;
  using gathered_type = GatheredSystem<B, storage_type, constants_type, state_type>;
  using records = ParticleRecords<storage_type>;
  using packet = ContactPacket<state_type>;
  using wall_packet = WallPacket<state_type>;
  using wall_set_type = typename simulation_type::wall_set_type;
  using hooks_type = StepExchange<B, storage_type>;

  // particles: the whole sample on rank 0 (what other ranks pass is not read); walls: with a Walls
  // policy, the walls at the start (the same on every rank). Collective.
  DistributedSimulation(Communicator comm, B backend, const ParticleSet& particles, law_table_type law,
                        heat_params heat = {}, SimulationConfig config = {}, DistributedOptions options = {})
      : DistributedSimulation(comm, backend, particles, std::move(law), heat, std::move(config), wall_set_type{}, options) {}
  DistributedSimulation(Communicator comm, B backend, const ParticleSet& particles, law_table_type law, heat_params heat,
                        SimulationConfig config, const wall_set_type& walls, DistributedOptions options = {})
      : comm_(comm), backend_(backend), law_(std::move(law)), heat_(heat), config_(std::move(config)), walls_(walls) {
    start(particles, {}, {}, {}, options, /*at_start=*/true);
  }
  // Resumes a checkpoint (on rank 0) taken on any number of ranks (checkpoint(), or a one-rank
  // Simulation's), with the walls the run started with. Collective.
  DistributedSimulation(Communicator comm, B backend, const Checkpoint<state_type>& cp, law_table_type law,
                        heat_params heat = {}, SimulationConfig config = {}, DistributedOptions options = {})
      : DistributedSimulation(comm, backend, cp, std::move(law), heat, std::move(config), wall_set_type{}, options) {}
  DistributedSimulation(Communicator comm, B backend, const Checkpoint<state_type>& cp, law_table_type law, heat_params heat,
                        SimulationConfig config, const wall_set_type& walls, DistributedOptions options = {})
      : comm_(comm), backend_(backend), law_(std::move(law)), heat_(heat), config_(std::move(config)), walls_(walls) {
    time_ = comm_.broadcast_value(cp.time);
    steps_ = comm_.broadcast_value(cp.steps);
    std::vector<WallMotionState> motions = comm_.root() ? cp.walls : std::vector<WallMotionState>{};
    comm_.broadcast(motions);
    start(cp.particles, cp.contacts, cp.wall_contacts, motions, options, /*at_start=*/false);
  }

  // ---- running (collective) ----------------------------------------------------------------------
  void step() {
    if (rebuild_due_) redistribute();
    const double start = MPI_Wtime(), waited = comm_.waited();
    std::exception_ptr error;
    hooks_type hooks(comm_, backend_, &ghosts_, ids_, owned_, total_);
    try {
      local_->step(hooks);
    } catch (const PeerFailed&) {  // another rank failed: settle() throws its message
    } catch (...) {
      error = std::current_exception();
      hooks.fail(simulation_type::heat_substepped || punches_);
    }
    ghosts_.refresh(comm_, backend_, local_->arrays().view());
    int due = 0;
    if constexpr (simulation_type::integrator_type::moves_particles)
      if (!error) due = local_->neighbor_list().needs_rebuild(backend_, raw(local_->arrays().position), local_->size());
    rebuild_due_ = settle(comm_, error, due);
    stats_.compute_since += (MPI_Wtime() - start) - (comm_.waited() - waited);
    time_ = local_->time();
    steps_ = local_->step_count();
    if (config_.guard_interval && steps_ % config_.guard_interval == 0) guard();
  }
  void run(std::size_t steps) {
    for (std::size_t k = 0; k < steps; ++k) step();
  }
  // New balanced slabs now, particles and contacts moved to them (step() does this when the
  // neighbour list must be rebuilt). Collective.
  void redistribute() {
    const ParticleSet here = local_->particles();
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < ids_.size(); ++k)
      if (owned_[k]) mine.push_back(k);
    distribute(here, mine, ids_, owned_contacts(), owned_wall_contacts(), wall_motions(), /*at_start=*/false);
  }

  // The same on every rank (as tms::Simulation's).
  void set_environment_temperature(double T_env) {
    environment_ = nullptr;
    fixed_environment_ = T_env;
    local_->set_environment_temperature(T_env);
  }
  void set_environment(std::function<double(double)> T_env_of_time) {
    environment_ = std::move(T_env_of_time);
    fixed_environment_.reset();
    local_->set_environment(environment_);
  }

  // ---- walls: where they are and their motion on every rank; their reports are collective -------------
  const auto& walls() const { return local_->walls(); }  // set(), motion(w), size() (report(w): wall_report)
  WallReport wall_report(int w) const {
    hooks_type sums(comm_, backend_, nullptr, ids_, owned_, total_);
    return local_->walls().report(w, sums);
  }
  std::vector<WallReport> wall_reports() const {
    std::vector<WallReport> out;
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w) out.push_back(wall_report(w));
    return out;
  }
  // As Simulation::walls().set_velocity / set_pressure; the same on every rank.
  void set_wall_velocity(int w, const Vec3& v) {
    local_->walls().set_velocity(w, v);
    wall_velocity_.resize(walls_.size());
    wall_velocity_[static_cast<std::size_t>(w)] = v;
  }
  void set_wall_pressure(int w, double pressure) { local_->walls().set_pressure(w, pressure); }

  // ---- state -----------------------------------------------------------------------------------
  double time() const { return time_; }
  std::size_t step_count() const { return steps_; }
  std::size_t size() const { return total_; }  // every rank's particles
  const SimulationConfig& config() const { return config_; }
  const Communicator& communicator() const { return comm_; }
  const SlabDecomposition& decomposition() const { return decomposition_; }
  const DistributionStats& stats() const { return stats_; }
  // This rank's Simulation (owned particles and ghosts, local index k is global id global_ids()[k]).
  const simulation_type& local() const { return *local_; }
  const std::vector<long long>& global_ids() const { return ids_; }
  const std::vector<unsigned char>& owned() const { return owned_; }
  // Heat on its own clock: the sub-steps (the same on every rank, and as on one rank).
  const HeatSubstepStats& heat_substeps() const { return local_->heat_substeps(); }
  // This rank's sampled steps' parts (config.profile_interval), over every Simulation it has had.
  StepProfile profile() const {
    StepProfile p = profile_;
    return p += local_->profile();
  }
  double ghost_width() const { return width_; }  // [m]

  // ---- the whole system on rank 0 (collective; empty or nothing elsewhere) ----------------------
  // Every particle's every field in global-id order, for observers (tms/distributed/gathered_system.hpp);
  // with_contacts: also every pair that touches or whose law's state is live (as contacts() lists them).
  std::optional<gathered_type> gather(bool with_contacts = false) const {
    auto arrays = gather_arrays<B, storage_type>(comm_, backend_, local_->arrays().view(), ids_, owned_, total_);
    std::vector<ContactRecord<state_type>> contacts;
    if (with_contacts) {
      std::vector<packet> mine;
      for (const auto& c : local_->contacts())
        if (owned_[c.i] && (c.active || c.overlap > 0)) mine.push_back({ids_[c.i], ids_[c.j], c.overlap, c.state, c.active});
      contacts = gather_contacts(comm_, mine);
    }
    if (!comm_.root()) return std::nullopt;
    using contacts_type = typename gathered_type::contacts_type;
    return gathered_type(backend_, std::move(arrays), local_->constants(),
                         with_contacts ? contacts_type(backend_, std::move(contacts), total_) : contacts_type{});
  }
  ParticleSet particles() const {
    const auto g = gather();
    return g ? g->particles() : ParticleSet{};
  }
  // What a one-rank Simulation's checkpoint() holds, bit for bit.
  Checkpoint<state_type> checkpoint() const {
    Checkpoint<state_type> cp;
    cp.particles = particles();
    cp.contacts = gather_contacts(comm_, owned_contacts());
    cp.time = time_;
    cp.steps = steps_;
    if constexpr (simulation_type::has_walls) {
      cp.wall_contacts = gather_wall_contacts(comm_, owned_wall_contacts(), walls_);
      cp.walls = local_->walls().motion_records();
    }
    return cp;
  }

  // ---- diagnostics: the one-rank reductions on rank 0, the result on every rank (collective) -----
  double kinetic_energy() const {
    return on_root([](const gathered_type& g) { return tms::kinetic_energy(g.backend(), g.arrays().view()); });
  }
  Vec3 linear_momentum() const {
    return on_root([](const gathered_type& g) { return tms::linear_momentum(g.backend(), g.arrays().view()); });
  }
  Vec3 angular_momentum() const {
    return on_root([](const gathered_type& g) { return tms::angular_momentum(g.backend(), g.arrays().view()); });
  }
  double total_heat_content() const {
    return on_root([](const gathered_type& g) {
      return tms::total_heat_content<physics_type>(g.backend(), g.arrays().view(), g.constants());
    });
  }
  // f(gathered system) on rank 0, its (trivially copyable) result broadcast to every rank.
  template <class F>
  auto on_root(F&& f) const {
    using R = decltype(f(std::declval<const gathered_type&>()));
    const auto g = gather();
    R value{};
    if (g) value = f(*g);
    return comm_.broadcast_value(value);
  }

  // The guard and the heat step limit (tms::Simulation::guard) over every rank: the same exception,
  // with the same global particle named, on every rank.
  void guard() {
    if constexpr (physics_type::heat_checked && !simulation_type::heat_substepped)
      if (config_.check_heat_stability) check_heat_step();
    const double worst = comm_.max(largest_step_displacement(backend_, local_->arrays().view(), config_.time_step));
    if (worst <= config_.max_step_displacement) return;
    std::vector<double> flat;
    const ParticleSet all = particles();
    for (std::size_t k = 0; k < all.size(); ++k) records::append(flat, static_cast<long long>(k), all, k);
    comm_.broadcast(flat);
    std::vector<long long> ids;
    report_instability(records::read(flat, ids), config_.time_step, config_.max_step_displacement, steps_, time_);
  }
  void check_heat_step() { local_->check_heat_step(max_stable_heat_step()); }
  // The stable heat step min_i C_i / sum_j G_ij over every rank [s] (Simulation::max_stable_heat_step's bits).
  double max_stable_heat_step() { return comm_.min(local_->max_stable_heat_step()); }

 private:
  void start(const ParticleSet& given, const std::vector<ContactRecord<state_type>>& contacts,
             const std::vector<WallContactRecord<state_type>>& wall_contacts, const std::vector<WallMotionState>& motions,
             DistributedOptions options, bool at_start) {
    ParticleSet p = comm_.root() ? given : ParticleSet{};
    p.complete();
    total_ = comm_.broadcast_value(p.size());
    settle(comm_, attempt([&] { check_radii(p); }), 0);
    const SampleExtent extent = sample_extent(p);
    const double rmax = comm_.broadcast_value(extent.largest_radius);
    validate(config_, rmax);
    skin_ = config_.skin > 0 ? config_.skin : 0.25 * rmax;
    if (options.axis < -1 || options.axis > 2)
      throw std::invalid_argument("tms::distributed::DistributedOptions: axis = " + std::to_string(options.axis) +
                                  "; allowed: 0 (x), 1 (y), 2 (z) or -1 (the longest extent)");
    axis_ = comm_.broadcast_value(options.axis >= 0 ? options.axis : extent.longest_axis);
    balance_ = options.balance;
    // The reach of the laws as the Simulation computes it (a Simulation of no particles).
    const simulation_type probe(backend_, ParticleSet{}, law_, heat_, local_config(0.0));
    width_ = (2.0 * rmax + probe.interaction_reach() + skin_) * (1.0 + 1e-9);
    std::vector<std::size_t> mine(p.size());
    std::vector<long long> ids(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) mine[k] = k, ids[k] = static_cast<long long>(k);
    std::vector<packet> packets;
    for (const auto& c : contacts)
      if (c.active) packets.push_back({c.i, c.j, c.overlap, c.state});
    std::vector<wall_packet> slots;
    for (const auto& w : wall_contacts) slots.push_back({w.particle, w});
    if constexpr (simulation_type::has_walls)
      for (int w = 0; w < static_cast<int>(walls_.size()); ++w)
        walls_.visit(w, [&](const auto& wall) { punches_ |= wall.motion.kind == WallMotion::Kind::pressure; });
    distribute(p, mine, ids, packets, slots, motions, at_start);
  }

  // The local Simulation's settings: no guard or heat check of its own (this class runs them over
  // every rank); the global skin, or the largest the local particles allow (a smaller local skin
  // rebuilds more often, and so redistributes sooner: still correct, the same bits).
  SimulationConfig local_config(double local_rmax) const {
    SimulationConfig c = config_;
    c.guard_interval = 0;
    c.check_heat_stability = false;
    c.skin = local_rmax > 0 ? std::min(skin_, 2.0 * local_rmax) : skin_;
    return c;
  }

  // The live contacts whose first particle this rank owns (each live pair once over the ranks), and the
  // (particle, wall) contacts of the particles it owns.
  std::vector<packet> owned_contacts() const {
    std::vector<packet> out;
    for (const auto& c : local_->contacts())
      if (c.active && owned_[c.i]) out.push_back({ids_[c.i], ids_[c.j], c.overlap, c.state});
    return out;
  }
  std::vector<wall_packet> owned_wall_contacts() const {
    std::vector<wall_packet> out;
    if constexpr (simulation_type::has_walls)
      for (const auto& r : local_->walls().contact_records())
        if (owned_[static_cast<std::size_t>(r.particle)]) out.push_back({ids_[static_cast<std::size_t>(r.particle)], r});
    return out;
  }
  std::vector<WallMotionState> wall_motions() const {
    if constexpr (simulation_type::has_walls) return local_->walls().motion_records();
    else return {};
  }

  // Sends particles `mine` of `source` (global ids `ids`, ascending), their contacts and wall contacts to
  // their new holders (tms/distributed/migration.hpp) and rebuilds this rank's Simulation. Collective.
  void distribute(const ParticleSet& source, const std::vector<std::size_t>& mine, const std::vector<long long>& ids,
                  const std::vector<packet>& contacts, const std::vector<wall_packet>& wall_contacts,
                  const std::vector<WallMotionState>& motions, bool at_start) {
    std::vector<double> axis_values;
    for (std::size_t k : mine) axis_values.push_back(along(source.position[k], axis_));
    decomposition_ = SlabDecomposition::balanced(comm_, axis_, axis_values, width_, cost_weight(mine.size()));
    Migration<state_type> m = migrate<storage_type>(comm_, decomposition_, source, mine, ids, contacts, wall_contacts);
    stats_.arrived += m.arrived;
    ids_ = std::move(m.ids);
    Checkpoint<state_type>& cp = m.checkpoint;
    owned_.assign(ids_.size(), 0);
    double local_rmax = 0;
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      owned_[k] = decomposition_.owner(along(cp.particles.position[k], axis_)) == comm_.rank();
      local_rmax = std::max(local_rmax, cp.particles.radius[k]);
    }
    cp.time = time_;
    cp.steps = steps_;
    cp.walls = motions;
    const bool first_start = !local_;
    if (local_) profile_ += local_->profile();
    const HeatSubstepStats substeps = local_ ? local_->heat_substeps() : HeatSubstepStats{};
    settle(comm_, attempt([&] {
      const SimulationConfig c = local_config(local_rmax);
      if (at_start) local_ = std::make_unique<simulation_type>(backend_, cp.particles, law_, heat_, c, walls_);
      else local_ = std::make_unique<simulation_type>(backend_, cp, law_, heat_, c, walls_);
    }), 0);
    if (environment_) local_->set_environment(environment_);
    else if (fixed_environment_) local_->set_environment_temperature(*fixed_environment_);
    if constexpr (simulation_type::has_walls)
      for (std::size_t w = 0; w < wall_velocity_.size(); ++w)
        if (wall_velocity_[w]) local_->walls().set_velocity(static_cast<int>(w), *wall_velocity_[w]);
    if constexpr (simulation_type::heat_substepped) local_->restore_heat_substeps(substeps);
    ghosts_.plan(backend_, decomposition_, to_host(backend_, local_->arrays().position), owned_, comm_.rank());
    stats_.owned = ghosts_.owned(), stats_.ghosts = ghosts_.ghosts();
    stats_.ghost_bytes_per_step = ghosts_.bytes_per_refresh();
    rebuild_due_ = false;
    ++stats_.redistributions;
    if constexpr (physics_type::heat_checked)  // as a Simulation: at the start, and at rebuilds unless sub-stepped
      if (config_.check_heat_stability && (first_start || !simulation_type::heat_substepped)) check_heat_step();
  }

  // The weight of each of this rank's `owned` particles for the next cuts (1 by count). Collective.
  long long cost_weight(std::size_t owned) {
    const bool measured = balance_ == Balance::measured_cost;
    stats_.cost_weight = measured ? measured_cost_weight(comm_, stats_.compute_since, owned) : 1;
    if (measured) stats_.measured_compute = stats_.compute_since;
    stats_.compute_since = 0;
    return stats_.cost_weight;
  }

  Communicator comm_;
  B backend_;
  law_table_type law_;
  heat_params heat_;
  SimulationConfig config_;
  wall_set_type walls_;                          // the walls at the start
  std::vector<std::optional<Vec3>> wall_velocity_;  // set_wall_velocity's, applied again at every rebuild
  bool punches_ = false;                         // a pressure-controlled wall: its load is summed in every step
  std::unique_ptr<simulation_type> local_;
  GhostExchange<B, storage_type> ghosts_;
  SlabDecomposition decomposition_;
  DistributionStats stats_;
  StepProfile profile_;  // the earlier local Simulations' (rebuilt at every migration)
  std::vector<long long> ids_;       // local index -> global id, ascending
  std::vector<unsigned char> owned_;  // local index -> owned by this rank
  std::function<double(double)> environment_;
  std::optional<double> fixed_environment_;
  std::size_t total_ = 0, steps_ = 0;
  double time_ = 0, skin_ = 0, width_ = 0;
  int axis_ = 0;
  Balance balance_ = Balance::particles;
  bool rebuild_due_ = false;
};

}  // namespace tms::distributed
