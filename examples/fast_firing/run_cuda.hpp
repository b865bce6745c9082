// run_cuda.hpp: the CUDA path of tms-fire, compiled by nvcc in run_cuda.cu (a TU without toml++) and
// called by fire::run (fire_run.hpp) when tms-fire is built with TMS_FIRE_WITH_CUDA.
#pragma once

#include <string>

#include <tms/io/scenario.hpp>

#include "fire_options.hpp"

namespace fire {

// Runs `sc` on tms::Cuda; `resolved` is tms::scenario_to_toml(sc). Returns an exit code; throws
// std::runtime_error when a real run (not --dry-run) finds no usable GPU.
int run_cuda(const Options& opt, const tms::Scenario& sc, const std::string& resolved);

}  // namespace fire
