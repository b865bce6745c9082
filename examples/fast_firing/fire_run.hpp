// fire_run.hpp: the host part of tms-fire: resolve the scenario (file or built-in default, --set,
// --resume) with toml++, then run it on the chosen backend. fire::run is the whole application as a
// function (main.cpp and the tests call it). The CUDA path is compiled apart, by nvcc, in run_cuda.cu
// (toml++ does not compile under nvcc): built with TMS_FIRE_WITH_CUDA, this calls fire::run_cuda.
#pragma once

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

// Resolves the scenario from the options (file or default, then --set, then checks).
inline tms::Scenario resolve_scenario(const Options& opt) {
  tms::Scenario s;
  if (!opt.resume_dir.empty()) {
    if (!opt.scenario_file.empty() || !opt.sets.empty())
      throw tms::ScenarioError("--resume continues the run exactly as it was: give no scenario file and no --set with it");
    const auto path = std::filesystem::path(opt.resume_dir) / "scenario.resolved.toml";
    if (!std::filesystem::exists(path))
      throw tms::ScenarioError(opt.resume_dir + ": not a tms-fire output folder (no scenario.resolved.toml)");
    return tms::read_scenario(path);
  }
  s = opt.scenario_file.empty() ? default_scenario() : tms::read_scenario(opt.scenario_file);
  for (const auto& a : opt.sets) tms::apply_override(s, a);
  tms::validate_scenario(s, opt.sets.empty() ? (opt.scenario_file.empty() ? "default scenario" : opt.scenario_file)
                                             : "scenario with --set");
  return s;
}

// Runs the application; never throws: errors are a message on opt.err and a non-zero code.
inline int run(const Options& opt) {
  try {
    if (opt.backend != "openmp" && opt.backend != "cuda")
      throw tms::ScenarioError("--backend " + opt.backend + ": allowed: openmp or cuda");
    if (opt.threads < 0) throw tms::ScenarioError("--threads " + std::to_string(opt.threads) + ": allowed: >= 0 (0: OpenMP default)");
    const tms::Scenario sc = resolve_scenario(opt);
    const std::string resolved = tms::scenario_to_toml(sc);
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

}  // namespace fire
