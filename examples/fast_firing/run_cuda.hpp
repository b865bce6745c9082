// run_cuda.hpp: the CUDA path of tms-fire, compiled by nvcc in run_cuda.cu (a TU without toml++) and
// called by fire::run (fire_run.hpp) when tms-fire is built with TMS_FIRE_WITH_CUDA.
#pragma once

#include <string>

#include <tms/io/scenario.hpp>

#include "fire_options.hpp"

namespace fire {

// Runs `sc` on tms::Cuda; `resolved` is tms::scenario_to_toml(sc). Returns an exit code; throws
// std::runtime_error when a real run (not --dry-run) finds no usable GPU. Under mpirun (rank 0): every
// rank's GPU is chosen first (one per rank, from its rank on its node) and listed; a rank without one
// makes it throw tms::ScenarioError naming that rank and its host.
int run_cuda(const Options& opt, const tms::Scenario& sc, const std::string& resolved);

#if defined(TMS_FIRE_WITH_MPI)
// A rank > 0 under mpirun with --backend cuda: its GPU (chosen with every rank's, run_cuda's part on
// rank 0), then its part of the run on tms::Cuda (fire::serve_with); returns rank 0's exit code.
int serve_cuda(const Options& opt, const tms::Scenario& sc);
#endif

}  // namespace fire
