// fire_mpi.hpp: tms-fire under mpirun (built with TMS_FIRE_WITH_MPI: TMS_ENABLE_MPI). The run is one
// tms::distributed::DistributedSimulation over MPI_COMM_WORLD (the same bits as one rank); rank 0 runs
// the application as without MPI, the other ranks serve it:
//
//   rank 0: fire::run as always (scenario, folder, checks, loop, every table, the checkpoint, the
//           messages), over Firing<D>, a Sim whose every call that needs the whole system sends an
//           order (Command) to the other ranks and then makes its collective part with them;
//   ranks > 0: serve(): take the resolved scenario, build the same model from rank 0's setup numbers,
//           make their part of the DistributedSimulation and of every order until quit.
//
// So only rank 0 reads the sample file or the checkpoint, prints, and writes, except each rank's own
// piece of a ParaView snapshot (particles_<step>_<rank>.vtu, joined by rank 0's particles_<step>.pvtu).
// The observers read a system gathered on rank 0 (DistributedSimulation::gather with its contacts),
// refreshed once per step that asks: the one-rank bits (tables byte-identical to a plain tms-fire's).
// A stop signal on any rank stops every rank after the same step (one reduction per step); a failure
// on any rank reaches rank 0 as the step's exception (tms::distributed's settle), and rank 0's exit
// code goes to every rank with quit.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <tms/distributed/distributed_simulation.hpp>
#include <tms/io/atomic_file.hpp>
#include <tms/analysis/necks.hpp>
#include <tms/core/diagnostics.hpp>
#include <tms/io/vtk.hpp>

#include "fire_signals.hpp"

namespace fire::mpi {

using tms::distributed::Communicator;

inline const Communicator& world() {
  static const Communicator c;
  return c;
}
inline bool root() { return world().root(); }

// What rank 0 asks the others to do with it (broadcast), and what it sends before the simulation.
enum class Command : int { quit, scenario, setup, step, observe, checkpoint, heat_limit, memory, pieces };
struct Order {
  Command command = Command::quit;
  int code = 0;             // quit: the exit code
  std::uint64_t value = 0;  // pieces: the step
  int flag = 0;             // pieces: write the material ids
};
inline void order(Command c, int code = 0, std::uint64_t value = 0, int flag = 0) {
  (void)world().broadcast_value(Order{c, code, value, flag});
}
inline Order next_order() { return world().broadcast_value(Order{}); }

// What the other ranks need, besides the resolved scenario, to build the model rank 0 built: numbers
// of the green body (or the checkpoint) that only rank 0 has read.
struct Setup {
  int resuming = 0;
  double numerical_diameter = 0;
  double environment_temperature = 0;
  std::vector<double> wall_placement;
};
inline void send_setup(Setup s) {
  order(Command::setup);
  (void)world().broadcast_value(s.resuming), (void)world().broadcast_value(s.numerical_diameter);
  (void)world().broadcast_value(s.environment_temperature);
  world().broadcast(s.wall_placement);
}
inline Setup receive_setup() {
  Setup s;
  s.resuming = world().broadcast_value(0);
  s.numerical_diameter = world().broadcast_value(0.0);
  s.environment_temperature = world().broadcast_value(0.0);
  world().broadcast(s.wall_placement);
  return s;
}

// A snapshot piece's name: particles_<step, 9 digits>_<rank, 4 digits>.vtu.
inline std::string piece_name(std::size_t step, int rank) {
  char name[64];
  std::snprintf(name, sizeof name, "particles_%09zu_%04d.vtu", step, rank);
  return name;
}

// ---- the collective part of each order, the same code on every rank ----------------------------
// A step; then the largest stop signal of any rank (0: none), which rank 0 takes as its own.
template <class D>
int step_part(D& d) {
  d.step();
  return world().max(std::vector<int>{StopSignals::requested()})[0];
}
template <class D>
struct Observed {
  std::optional<typename D::gathered_type> system;  // rank 0: every particle and contact
  std::vector<tms::WallReport> reports;
};
template <class D>
Observed<D> observe_part(const D& d) {
  Observed<D> o;
  o.system = d.gather(/*with_contacts=*/true);
  if constexpr (D::simulation_type::has_walls) o.reports = d.wall_reports();
  return o;
}
template <class D>
double memory_part(const D& d) {
  return static_cast<double>(world().sum(static_cast<long long>(d.local().memory_bytes())));
}
// This rank's piece of the snapshot of `step` (its owned particles in global-id order, with their
// coordination and neck ratio from its contacts, which hold every contact of an owned particle, and
// their global ids), written into dir; returns the piece's text. A failure on any rank throws on all.
template <class D>
std::string pieces_part(const D& d, const std::filesystem::path& dir, std::size_t step, bool material) {
  using records = typename D::records;
  std::string text;
  tms::distributed::settle(world(), tms::distributed::attempt([&] {
    const tms::ParticleSet local = d.local().particles();
    const auto contacts = d.local().contacts();
    const std::vector<int> z = tms::coordination_numbers(local.size(), contacts);
    const std::vector<double> neck = tms::particle_neck_ratios(local, contacts);
    std::vector<double> flat;
    tms::VtuFields f;
    f.material = material;
    for (std::size_t k = 0; k < local.size(); ++k) {
      if (!d.owned()[k]) continue;
      records::append(flat, d.global_ids()[k], local, k);
      f.coordination.push_back(z[k]);
      f.neck_ratio.push_back(neck[k]);
    }
    std::vector<long long> ids;
    const tms::ParticleSet piece = records::read(flat, ids);
    f.extra.push_back({"id", std::vector<double>(ids.begin(), ids.end())});
    text = tms::vtu_text(piece, f);
    tms::write_file_atomic(dir / piece_name(step, world().rank()), text);
  }), 0);
  return text;
}

// tms-fire's decomposition: slabs across the sample's longest extent, balanced by measured cost (a firing's
// hot rim sinters at several times the cost per pair of its cold core). The results are the same bits under
// any balance; only the speed differs (docs/distributed.md).
inline tms::distributed::DistributedOptions distribution() {
  tms::distributed::DistributedOptions o;
  o.balance = tms::distributed::Balance::measured_cost;
  return o;
}
// The start-up report's line for it, on more than one rank (empty on one); rank 0's alone (no collective).
template <class D>
std::string distribution_line(const D& d) {
  if (world().size() < 2) return {};
  const char* axis[] = {"x", "y", "z"};
  return "tms-fire: " + std::to_string(world().size()) + " MPI ranks, slabs along " + axis[d.decomposition().axis()] +
         ", balanced by measured compute time at each migration (the same bits as one rank)\n";
}

// ---- rank 0's Sim ------------------------------------------------------------------------------
// What run_with and FiringRun use of a tms::Simulation, over a DistributedSimulation D: each call that
// needs the whole system orders the other ranks to join it. The observers (tms/analysis/, the tables,
// the profiles, the walls' reports) read the system gathered on rank 0, once per step.
template <class D>
class Firing {
 public:
  using distributed_type = D;
  using simulation_type = typename D::simulation_type;
  using gathered_type = typename D::gathered_type;
  using state_type = typename D::state_type;
  using backend_type = typename simulation_type::backend_type;
  using arrays_type = typename gathered_type::arrays_type;
  static constexpr bool has_walls = simulation_type::has_walls;

  // The walls as every rank has them, with the reports of the observed step.
  struct ObservedWalls {
    const Firing& f;
    const auto& set() const { return f.d_.walls().set(); }
    std::vector<tms::WallReport> reports() const { return f.observed_reports(); }
    tms::WallReport report(int w) const { return f.observed_reports().at(static_cast<std::size_t>(w)); }
  };

  // As tms::Simulation's constructors (a ParticleSet or a Checkpoint, read on this rank only). Collective.
  template <class Input, class... Rest>
  Firing(const backend_type& backend, const Input& input, Rest&&... rest)
      : d_(world(), backend, input, std::forward<Rest>(rest)..., distribution()) {}
  const D& distributed() const { return d_; }

  void step() {
    order(Command::step);
    if (const int signal = step_part(d_); signal != 0 && StopSignals::requested() == 0) stop_signal.store(signal);
  }
  std::size_t step_count() const { return d_.step_count(); }
  double time() const { return d_.time(); }
  double time_step() const { return d_.config().time_step; }
  const tms::SimulationConfig& config() const { return d_.config(); }
  std::size_t size() const { return d_.size(); }
  double environment_temperature() const { return d_.local().environment_temperature(); }
  void set_environment(std::function<double(double)> f) { d_.set_environment(std::move(f)); }  // the same on every rank
  const tms::HeatSubstepStats& heat_substeps() const { return d_.heat_substeps(); }
  tms::StepProfile profile() const { return d_.profile(); }  // rank 0's part
  std::size_t memory_bytes() const {
    order(Command::memory);
    return static_cast<std::size_t>(memory_part(d_));
  }
  double max_stable_heat_step() {
    order(Command::heat_limit);
    return d_.max_stable_heat_step();
  }
  tms::Checkpoint<state_type> checkpoint() const {
    order(Command::checkpoint);
    return d_.checkpoint();
  }
  // The snapshot of `step` as one piece per rank, each written by its rank into dir (material: write
  // the material ids); returns the .pvtu text that joins them.
  std::string write_pieces(const std::filesystem::path& dir, std::size_t step, bool material) const {
    order(Command::pieces, 0, step, material ? 1 : 0);
    const std::string piece = pieces_part(d_, dir, step, material);
    std::vector<std::string> names;
    for (int r = 0; r < world().size(); ++r) names.push_back(piece_name(step, r));
    return tms::pvtu_text(piece, names);
  }

  // ---- the observed system ------------------------------------------------------------------------
  const gathered_type& observed() const {
    if (!observed_ || observed_step_ != d_.step_count()) {
      order(Command::observe);
      observed_ = observe_part(d_);
      observed_step_ = d_.step_count();
    }
    return *observed_->system;
  }
  const backend_type& backend() const { return observed().backend(); }
  const arrays_type& arrays() const { return observed().arrays(); }
  const auto& neighbor_list() const { return observed().neighbor_list(); }
  const auto& contact_states() const { return observed().contact_states(); }
  const auto& contact_active() const { return observed().contact_active(); }
  static TMS_HD TMS_INLINE bool contact_live(unsigned char flag) { return gathered_type::contact_live(flag); }
  tms::ParticleSet particles() const { return observed().particles(); }
  tms::ParticleSet particle_geometry() const { return observed().particle_geometry(); }
  // Every pair that touches or whose law's state is live (a Simulation's lists every listed pair; the
  // others, apart, count in no observable).
  std::vector<tms::ContactRecord<state_type>> contacts() const { return observed().contacts(); }
  double kinetic_energy() const { return tms::kinetic_energy(observed().backend(), observed().arrays().view()); }
  ObservedWalls walls() const { return {*this}; }

 private:
  const std::vector<tms::WallReport>& observed_reports() const {
    observed();
    return observed_->reports;
  }
  D d_;
  mutable std::optional<Observed<D>> observed_;
  mutable std::size_t observed_step_ = 0;
};

// ---- the other ranks ---------------------------------------------------------------------------
// The DistributedSimulation of a Simulation's policies.
template <class Sim>
struct distributed_of;
template <class B, class... Policies>
struct distributed_of<tms::Simulation<B, Policies...>> {
  using type = tms::distributed::DistributedSimulation<B, Policies...>;
};

// Waits for rank 0's quit (after a part that failed on every rank before the serving began).
inline int wait_for_quit() {
  for (;;)
    if (const Order o = next_order(); o.command == Command::quit) return o.code;
}

// Serves rank 0's orders with this rank's part of D until quit; returns rank 0's exit code. A part
// that throws has thrown on every rank (rank 0 decides what follows).
template <class D>
int serve(D& d, const std::filesystem::path& dir) {
  StopSignals signals;  // a signal is reported to rank 0 after the next step, never acted on here
  for (;;) {
    const Order o = next_order();
    try {
      switch (o.command) {
        case Command::quit: return o.code;
        case Command::step: (void)step_part(d); break;
        case Command::observe: (void)observe_part(d); break;
        case Command::checkpoint: (void)d.checkpoint(); break;
        case Command::heat_limit: (void)d.max_stable_heat_step(); break;
        case Command::memory: (void)memory_part(d); break;
        case Command::pieces: (void)pieces_part(d, dir, static_cast<std::size_t>(o.value), o.flag != 0); break;
        default: break;
      }
    } catch (...) {
    }
  }
}

}  // namespace fire::mpi
