// fire_run.hpp: the host part of tms-fire: resolve the scenario (file or built-in default, --set,
// --resume) with toml++, then run it on the chosen backend. fire::run is the whole application as a
// function (main.cpp and the tests call it). The CUDA path is compiled apart, by nvcc, in run_cuda.cu
// (toml++ does not compile under nvcc): built with TMS_FIRE_WITH_CUDA, this calls fire::run_cuda.
#pragma once

#include <cmath>
#include <exception>
#include <filesystem>
#include <string>

#include <tms/io/scenario.hpp>
#include <tms/io/scenario_toml.hpp>

#include "fire_app.hpp"
#include "fire_options.hpp"
#if defined(TMS_FIRE_WITH_CUDA)
#include "run_cuda.hpp"
#endif

namespace fire {

// Checks the options that need no scenario.
inline void check_options(const Options& opt) {
  if (opt.backend != "openmp" && opt.backend != "cuda")
    throw tms::ScenarioError("--backend " + opt.backend + ": allowed: openmp or cuda");
  if (opt.threads < 0) throw tms::ScenarioError("--threads " + std::to_string(opt.threads) + ": allowed: >= 0 (0: OpenMP default)");
  if (!std::isfinite(opt.max_wall_time) || opt.max_wall_time < 0)
    throw tms::ScenarioError("--max-wall-time " + detail::g(opt.max_wall_time) + ": allowed: a number of seconds >= 0 (0: no limit)");
  if (!opt.resume_dir.empty()) {
    if (!opt.scenario_file.empty() || !opt.sets.empty())
      throw tms::ScenarioError("--resume continues the run exactly as it was: give no scenario file and no --set with it");
    if (!opt.out_dir.empty())
      throw tms::ScenarioError("--resume " + opt.resume_dir + " continues in that folder: give no --out with it");
    if (opt.overwrite) throw tms::ScenarioError("--resume continues a run, --overwrite replaces it: give one of them");
  }
}

// Resolves the scenario from the options: the file (or the built-in default), then the --set
// overrides, then the checks. A --set is the same as that line in the scenario file, so a relative
// [sample] file from --set is taken relative to the scenario file (to the working folder without one);
// every path ends up absolute.
inline tms::Scenario resolve_scenario(const Options& opt) {
  namespace fs = std::filesystem;
  if (!opt.resume_dir.empty()) {
    const auto path = fs::path(opt.resume_dir) / "scenario.resolved.toml";
    if (!fs::exists(path)) throw tms::ScenarioError(opt.resume_dir + ": not a tms-fire output folder (no scenario.resolved.toml)");
    return tms::read_scenario(path);
  }
  if (!opt.scenario_file.empty() && fs::is_directory(opt.scenario_file))
    throw tms::ScenarioError(opt.scenario_file + ": is a folder, not a scenario file (TOML)" +
                             (fs::exists(fs::path(opt.scenario_file) / "scenario.resolved.toml")
                                  ? std::string("; it holds a run: continue it with tms-fire --resume ") + opt.scenario_file
                                  : std::string()));
  tms::Scenario s = opt.scenario_file.empty() ? default_scenario() : tms::read_scenario(opt.scenario_file);
  const std::string file_before = s.sample.file;
  for (const auto& a : opt.sets) tms::apply_override(s, a);
  if (s.sample.file != file_before && !s.sample.file.empty() && fs::path(s.sample.file).is_relative()) {
    const fs::path base = opt.scenario_file.empty() ? fs::current_path() : fs::absolute(opt.scenario_file).parent_path();
    s.sample.file = (base / s.sample.file).lexically_normal().string();
  }
  const std::string where = opt.sets.empty() ? (opt.scenario_file.empty() ? "default scenario" : opt.scenario_file)
                                              : "scenario with --set";
  tms::validate_scenario(s, where);
  if (s.scaling.mass_scale == 0) {  // "auto": first, since the step follows from it
    const std::string why = choose_mass_scale(s);
    if (!opt.quiet) *opt.err << "tms-fire: " << why << "\n";
    tms::validate_scenario(s, where + " (" + why + ")");
  }
  if (s.time.time_step == 0) {  // "auto": chosen now, so that scenario.resolved.toml holds the number
    const std::string why = choose_time_step(s);
    if (!opt.quiet) *opt.err << "tms-fire: " << why << "\n";
    tms::validate_scenario(s, where + " (" + why + ")");
  }
  return s;
}

// Runs the application on this process (rank 0 under mpirun); never throws: errors are a message on
// opt.err and a non-zero code.
inline int run_here(const Options& opt) {
  try {
    check_options(opt);
    const tms::Scenario sc = resolve_scenario(opt);
    const std::string resolved = tms::scenario_to_toml(sc);
#if defined(TMS_FIRE_WITH_MPI)
    mpi::order(mpi::Command::scenario);  // the other ranks take the scenario (and serve the run)
    (void)mpi::world().broadcast(resolved);
#endif
    if (opt.backend == "cuda") {
#if defined(TMS_FIRE_WITH_CUDA)
      return run_cuda(opt, sc, resolved);
#else
      throw tms::ScenarioError("--backend cuda: this tms-fire was built without CUDA (configure with the cuda preset, "
                               "TMS_ENABLE_CUDA=ON, on a machine with nvcc); use --backend openmp");
#endif
    }
    return run_backend(tms::OpenMP{opt.threads}, opt, sc, resolved);
  } catch (const tms::ScenarioError& e) {
    *opt.err << "tms-fire: " << e.what() << "\n";
    return exit_usage;
  } catch (const std::exception& e) {
    *opt.err << "tms-fire: " << e.what() << "\n";
    return exit_error;
  }
}

#if defined(TMS_FIRE_WITH_MPI)
// A rank > 0 under mpirun: rank 0's resolved scenario, then its part of the run (fire_mpi.hpp); returns
// rank 0's exit code. It prints nothing.
inline int serve(const Options& opt) {
  const mpi::Order o = mpi::next_order();
  if (o.command != mpi::Command::scenario) return o.code;
  const std::string resolved = mpi::world().broadcast(std::string());
  try {
    const tms::Scenario sc = tms::parse_scenario(resolved, "the scenario from rank 0");
    if (opt.backend == "cuda") {  // every rank parses the same command line
#if defined(TMS_FIRE_WITH_CUDA)
      return serve_cuda(opt, sc);
#else
      return mpi::wait_for_quit();  // rank 0 refuses it (built without CUDA)
#endif
    }
    return with_model(sc, [&]<class Props, int Powders, bool WithWalls>() {
      return serve_with<tms::OpenMP, Props, Powders, WithWalls>(tms::OpenMP{opt.threads}, opt, sc);
    });
  } catch (...) {  // cannot be: rank 0 read it; wait for its word
    return mpi::wait_for_quit();
  }
}
#endif

// Runs the application: fire::run_here; under mpirun (built with MPI) on rank 0, while the other ranks
// serve it, which rank 0's exit code ends.
inline int run(const Options& opt) {
#if defined(TMS_FIRE_WITH_MPI)
  if (!mpi::root()) return serve(opt);
  const int code = run_here(opt);
  mpi::order(mpi::Command::quit, code);
  return code;
#else
  return run_here(opt);
#endif
}

}  // namespace fire
