// fire_app.hpp: the simulation part of tms-fire (MODEL.md 6-9), templated on the backend, for a
// scenario already resolved. No toml++ here, so nvcc compiles it (run_cuda.cu); resolving the scenario
// from files and --set, and fire::run, are in fire_run.hpp (host only). main.cpp parses the command line.
//
// run_with reads as the run goes:
//   1. the output folder: may this run write there? (fire_folder.hpp; nothing is written yet)
//   2. the plan: steps and outputs, the sample's numbers (fire_plan.hpp)
//   3. the set-up: the green body (fire_green_body.hpp) or the checkpoint, the simulation, and every
//      check (time step, heat step, overlaps, the first row); the dry run stops here
//   4. the folder made ready, scenario.resolved.toml written
//   5. the run and its outputs (fire_loop.hpp), the summary and the plots (fire_report.hpp)
// Every file that could be lost is touched only after step 3 has passed, so a run that fails at once
// leaves an earlier run's outputs as they were.
#pragma once

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <unistd.h>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>
#include <tms/analysis/density.hpp>
#include <tms/analysis/necks.hpp>
#include <tms/analysis/particle_sums.hpp>
#include <tms/io/atomic_file.hpp>
#include <tms/io/checkpoint.hpp>
#include <tms/io/scenario.hpp>

#include "fire_folder.hpp"
#include "fire_green_body.hpp"
#include "fire_loop.hpp"
#include "fire_model.hpp"
#include "fire_options.hpp"
#include "fire_plan.hpp"
#include "fire_report.hpp"
#include "fire_state.hpp"
#include "fire_walls.hpp"
#if defined(TMS_FIRE_WITH_MPI)
#include "fire_mpi.hpp"
#endif

namespace fire {

inline OutputFolder::Mode folder_mode(const Options& opt) {
  return !opt.resume_dir.empty() ? OutputFolder::Mode::resume : opt.overwrite ? OutputFolder::Mode::overwrite : OutputFolder::Mode::fresh;
}

// A host run needs about 1 kB per particle (docs/fast_firing.md: 0.7-0.93 kB measured); refuse what
// cannot fit this machine's memory before generating or reading it.
template <class B>
void check_host_memory(const B& backend, double particles) {
  if constexpr (requires { backend.thread_count(); }) {
    const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
    if (memory > 0 && particles * 1e3 > memory)
      throw tms::ScenarioError("the sample has about " + tms::detail::format_number(particles) + " particles, which need about " +
                               detail::fixed("%.3g", particles * 1e-6) + " GB; this machine has " +
                               detail::fixed("%.3g", memory * 1e-9) + " GB: use a smaller sample or --backend cuda");
  }
}

// A read body as no generated one can be: a neck wider than the particle (overlap > R*, r_c/R > 1) is
// no green contact but a duplicated line or a position in the wrong unit; a particle that its velocity
// (or spin) moves by more than the guard's max_step_displacement radii per step makes the run unstable
// at once.
template <class Sim>
void check_read_body(const Sim& sim, const std::string& file) {
  const tms::ParticleSet p = sim.particles();
  for (const auto& c : sim.contacts()) {
    const double ri = p.radius[c.i], rj = p.radius[c.j], R = ri * rj / (ri + rj);
    if (c.overlap > R)
      throw std::runtime_error(file + ": particles " + std::to_string(c.i + 1) + " and " + std::to_string(c.j + 1) +
                               " of the file overlap by " + detail::fixed("%.3g", c.overlap) + " m, " +
                               detail::fixed("%.0f", 100 * c.overlap / std::min(ri, rj)) +
                               " % of the smaller radius: a neck wider than the particle (r_c/R > 1), which no green body "
                               "has. A duplicated line, or a position in the wrong unit?");
  }
  const double dt = sim.time_step(), limit = sim.config().max_step_displacement;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double moves = std::max(tms::norm(p.velocity[i]) * dt / p.radius[i], tms::norm(p.angular_velocity[i]) * dt);
    if (!(moves <= limit))
      throw std::runtime_error(file + ": particle " + std::to_string(i + 1) + " of the file moves (or turns) " +
                               detail::fixed("%.3g", moves) + " radii in one step of " + detail::fixed("%g", dt) +
                               " s at its velocity (vx, vy, vz, wx, wy, wz); a stable run allows " + detail::fixed("%g", limit) +
                               ": leave the velocity columns out (at rest) or give smaller ones");
  }
}

// The model of a run, the same on every rank: the heat parameters, the config, the law table and the
// walls, from the resolved scenario, its plan (dt, the thermal scaling) and what the green body (or the
// checkpoint) fixed: the furnace temperature at the start, the walls' placement.
template <class Props, int Powders, bool WithWalls>
struct Model {
  static_assert(!WithWalls || Powders == 2, "fire::Model: a run with walls has the law table of two powders and two walls");
  using Heat = HeatModel<PropertiesOf<Props, Powders>>;
  using Materials = tms::Materials<WithWalls ? Powders + wall_material_slots : Powders>;
  template <class B>
  using simulation = std::conditional_t<WithWalls, tms::Simulation<B, Law, Heat, Materials, HeatIntegration, WallShapes>,
                                        tms::Simulation<B, Law, Heat, Materials, HeatIntegration>>;
  typename Heat::Params heat;
  tms::SimulationConfig cfg;
  std::conditional_t<WithWalls, tms::PairTable<Law::Params, 2 + wall_material_slots>, tms::PairTable<Law::Params, Powders>> law;
  FireWallSet walls;  // empty without walls

  Model(const tms::Scenario& sc, const Plan& plan, double environment_temperature, const std::vector<double>& placement)
      : heat(make_heat<Props, Powders>(sc, plan.scaling)) {
    cfg.time_step = plan.dt;
    cfg.density = sc.material.density;
    if constexpr (Powders == 2) cfg.material_densities = {sc.material.density, sc.powder2.density};
    if constexpr (WithWalls) cfg.material_densities = {sc.material.density, sc.powder2.density, sc.material.density, sc.material.density};
    cfg.mass_scale = sc.scaling.mass_scale;
    cfg.skin = sc.time.skin;
    cfg.check_heat_stability = false;  // check_heat_step: the same check, with advice in the scenario's keys
    cfg.profile_interval = 100;        // the heat sub-steps' share of the step time, for the report
    cfg.environment_temperature = environment_temperature;
    if constexpr (WithWalls) {
      law = make_wall_laws(sc);
      walls = make_walls(sc, placement);
    } else {
      law = make_laws<Powders>(sc);
    }
  }
  // Sim(lead..., law, heat, cfg[, walls]): lead is (backend, a ParticleSet or a Checkpoint), with a
  // communicator first for a DistributedSimulation.
  template <class Sim, class... Lead>
  Sim make(const Lead&... lead) const {
    if constexpr (WithWalls) return Sim(lead..., law, heat, cfg, walls);
    else return Sim(lead..., law, heat, cfg);
  }
#if defined(TMS_FIRE_WITH_MPI)
  // The same with a DistributedSimulation's options last (mpi::distribution()).
  template <class D, class... Lead>
  D make_distributed(const tms::distributed::DistributedOptions& options, const Lead&... lead) const {
    if constexpr (WithWalls) return D(lead..., law, heat, cfg, walls, options);
    else return D(lead..., law, heat, cfg, options);
  }
#endif
};

// `resolved` is the scenario as TOML (tms::scenario_to_toml(sc)): printed by the dry run, written as
// scenario.resolved.toml and hashed into the checkpoint signature. WithWalls: the scenario's [[walls]]
// (fire_walls.hpp), with Powders = 2 and the walls' two materials after the powders'. Built with MPI,
// the Sim is the distributed one (fire_mpi.hpp), which the other ranks serve.
template <class B, class Props, int Powders, bool WithWalls = false>
int run_with(const B& backend, const Options& opt, const tms::Scenario& sc, const std::string& resolved) {
  using M = Model<Props, Powders, WithWalls>;
  using Heat = typename M::Heat;
#if defined(TMS_FIRE_WITH_MPI)
  using Sim = mpi::Firing<typename mpi::distributed_of<typename M::template simulation<B>>::type>;
#else
  using Sim = typename M::template simulation<B>;
#endif
  std::ostream& err = *opt.err;
  const bool resuming = !opt.resume_dir.empty();

  // 1. the folder
  OutputFolder folder = OutputFolder::check(output_dir(opt), folder_mode(opt));

  // 2. the plan (a dry run estimates a generated sample too large to generate in seconds)
  const bool generated = sc.sample.source == "generate";
  if (generated && !resuming) check_host_memory(backend, estimated_particles(sc));
  if (opt.dry_run && generated && estimated_particles(sc) > dry_run_generate_limit) {
    Plan plan = estimate<Props>(sc);
    add_time_scales(plan, sc);
    *opt.out << dry_run_report(resolved, sc, plan);
    return exit_ok;
  }
  Plan plan = schedule(sc);

  // 3. the set-up: the body or the checkpoint, the simulation, the checks
  RunState st;
  if constexpr (WithWalls) st.use_walls(sc.walls.size());
  tms::Checkpoint<State> cp;
  tms::ParticleSet green;
  double last_checkpoint_time = -1;
  const std::string sig = signature(resolved);
  if (resuming) {
    std::string blob;
    cp = tms::read_checkpoint<State>(folder.path() / checkpoint_file, sig, &blob);
    st.deserialise(blob);
    green = cp.particles;
    last_checkpoint_time = cp.time;
    plan.unscaled_radius = sc.sample.particle_radius;
    if (!generated) {
      double mean = 0;
      for (double r : green.radius) mean += r;
      plan.unscaled_radius = mean / static_cast<double>(green.size()) / sc.sample.radius_scale;
    }
    if (!opt.quiet && !opt.dry_run)
      err << "tms-fire: resuming " << folder.path().string() << " at t = " << cp.time << " s (step " << cp.steps << ")\n";
  } else {
    GreenBody gb = make_green_body(backend, sc);
    if (!opt.quiet && !opt.dry_run) err << "tms-fire: " << gb.report;
    if (!generated) check_host_memory(backend, static_cast<double>(gb.particles.size()));
    green = std::move(gb.particles);
    st.pores = gb.pores;
    plan.unscaled_radius = gb.unscaled_radius;
  }
  if (!resuming) st.numerical_diameter = numerical_diameter(sc, green);  // a resumed run keeps the green body's
  plan.particles = green.size();
  for (auto f : green.flags) plan.outer += (f & tms::flag::outer) != 0;
  plan.pores = st.pores.size();
  plan.numerical_diameter = st.numerical_diameter;
  plan.scaling = sc.thermal_scaling(plan.numerical_diameter);
  const tms::FurnaceProgram furnace = make_furnace(sc);
  if constexpr (WithWalls)  // placed on the green body at the start; a resumed run's as they were placed
    if (!resuming) st.wall_placement = place_walls(sc, green, plan.unscaled_radius, opt.scenario_file);
  const M model(sc, plan, furnace.temperature(resuming ? cp.time : 0.0), st.wall_placement);
  const auto& heat = model.heat;
  if constexpr (WithWalls)
    if (!resuming) check_walls_at_start(sc, model.walls, green, plan.dt, model.cfg.max_step_displacement, opt.scenario_file);
#if defined(TMS_FIRE_WITH_MPI)
  mpi::send_setup({resuming, st.numerical_diameter, model.cfg.environment_temperature, st.wall_placement});
#endif
  Sim sim = resuming ? model.template make<Sim>(backend, cp) : model.template make<Sim>(backend, green);
  sim.set_environment([furnace](double t) { return furnace.temperature(t); });
  if (!resuming && !generated) check_read_body(sim, sc.sample.file);
  check_heat_step<Heat>(sim, heat, sc, plan.scaling, sim.environment_temperature());
  measure(plan, sc, sim, green);
  if (!resuming) {  // the reference of every series row: the sample's size and solid volume now
    st.reference.initial = tms::sample_dimensions(sim);
    st.reference.initial_density = tms::solid_volume(sim.particles(), sim.contacts()) / st.reference.initial.volume;
    if constexpr (WithWalls) st.reference.initial_layers = tms::end_layer_diameters(sim, layer_thickness(plan.unscaled_radius));
    try {
      (void)series_row(st.series, observe(sim, st.reference, 0.0, furnace.temperature(0.0), plan.unscaled_radius));
    } catch (const NonFiniteValue& e) {
      throw std::runtime_error(std::string("the first row: ") + e.what() + ". Likely cause: " + e.cause);
    }
  }
  if constexpr (WithWalls)
    if (!opt.quiet) err << "tms-fire: walls at the start:\n" << wall_report(sc, sim, st.wall_placement);
  if (opt.dry_run) {
    *opt.out << dry_run_report(resolved, sc, plan);
    return exit_ok;
  }

  // 4. the folder made ready (an earlier run's files go only now), the resolved scenario
  const std::string prepared = folder.prepare();
  if (!resuming) tms::write_file_atomic(folder.path() / resolved_file, resolved);
  if (!opt.quiet) {
    if (!prepared.empty()) err << "tms-fire: " << prepared << "\n";
    err << start_line(backend, plan, static_cast<double>(sim.memory_bytes()), sim.size());
#if defined(TMS_FIRE_WITH_MPI)
    err << mpi::distribution_line(sim.distributed());
#endif
    err << plan.time_scales;
  }

  // 5. the run, its outputs and the summary
  FiringRun<Sim, Heat> run(sim, opt, sc, plan, heat, st, folder, sig, last_checkpoint_time);
  return run.run();
}

// The simulation's type from the scenario: the properties (alumina correlations or constants), one
// powder or two ([powder2] volume_fraction > 0: tms::Materials<2>), and walls or none ([[walls]]:
// tms::Materials<4>, fire_walls.hpp).
// f.template operator()<Props, Powders, WithWalls>() for the scenario's model.
template <class F>
int with_model(const tms::Scenario& sc, F&& f) {
  using Alumina = tms::AluminaProperties;
  using Constant = tms::ConstantProperties;
  const bool constant = sc.material.properties == "constant", two = sc.powder2.volume_fraction > 0;
  if (!sc.walls.empty()) return constant ? f.template operator()<Constant, 2, true>() : f.template operator()<Alumina, 2, true>();
  if (constant) return two ? f.template operator()<Constant, 2, false>() : f.template operator()<Constant, 1, false>();
  return two ? f.template operator()<Alumina, 2, false>() : f.template operator()<Alumina, 1, false>();
}
template <class B>
int run_backend(const B& backend, const Options& opt, const tms::Scenario& sc, const std::string& resolved) {
  return with_model(sc, [&]<class Props, int Powders, bool WithWalls>() {
    return run_with<B, Props, Powders, WithWalls>(backend, opt, sc, resolved);
  });
}

#if defined(TMS_FIRE_WITH_MPI)
// A rank > 0's part of run_with: the same model from rank 0's setup (or quit before it), its part of
// the DistributedSimulation, then rank 0's orders until quit; returns rank 0's exit code.
template <class B, class Props, int Powders, bool WithWalls>
int serve_with(const B& backend, const Options& opt, const tms::Scenario& sc) {
  using M = Model<Props, Powders, WithWalls>;
  using D = typename mpi::distributed_of<typename M::template simulation<B>>::type;
  const mpi::Order o = mpi::next_order();
  if (o.command != mpi::Command::setup) return o.code;
  const mpi::Setup setup = mpi::receive_setup();
  Plan plan = schedule(sc);
  plan.scaling = sc.thermal_scaling(setup.numerical_diameter);
  const M model(sc, plan, setup.environment_temperature, setup.wall_placement);
  std::optional<D> d;
  try {  // what rank 0 passes is read; a failure here is every rank's
    if (setup.resuming)
      d.emplace(model.template make_distributed<D>(mpi::distribution(), mpi::world(), backend, tms::Checkpoint<State>{}));
    else d.emplace(model.template make_distributed<D>(mpi::distribution(), mpi::world(), backend, tms::ParticleSet{}));
  } catch (...) {
    return mpi::wait_for_quit();
  }
  const tms::FurnaceProgram furnace = make_furnace(sc);
  d->set_environment([furnace](double t) { return furnace.temperature(t); });
  return mpi::serve(*d, output_dir(opt));
}
#endif

}  // namespace fire
