// fire_options.hpp: tms-fire's command-line options and exit codes, shared by the host part
// (main.cpp, fire_run.hpp) and the simulation part (fire_app.hpp, run_cuda.cu).
#pragma once

#include <cstddef>
#include <iostream>
#include <string>
#include <vector>

#include "tms/config.hpp"

namespace fire {

inline constexpr const char* version = TMS_VERSION_STRING;
inline constexpr const char* default_out_dir = "fire-out";

struct Options {
  std::string scenario_file;          // empty: the built-in default
  std::string out_dir;                // empty: default_out_dir (so that --out with --resume can be refused)
  std::vector<std::string> sets;      // section.key=value overrides
  std::string backend = "openmp";
  int threads = 0;                    // 0: OpenMP default
  std::string resume_dir;             // continue the run in this folder
  bool overwrite = false;             // replace the outputs of an earlier run in out_dir (fire_folder.hpp)
  bool dry_run = false;
  bool quiet = false;
  double max_wall_time = 0;           // [s] stop cleanly (outputs, checkpoint, resume hint) after this wall time (0: never)
  std::size_t stop_after_steps = 0;   // testing: behave as if SIGINT arrived after this many steps (0: never)
  std::ostream* out = &std::cout;     // resolved parameters and summary
  std::ostream* err = &std::cerr;     // progress and errors
};

// The folder a run writes to.
inline std::string output_dir(const Options& o) {
  return !o.resume_dir.empty() ? o.resume_dir : o.out_dir.empty() ? std::string(default_out_dir) : o.out_dir;
}

// Exit codes. exit_wall_limit: stopped at --max-wall-time with consistent outputs and a checkpoint
// (continue with --resume). A stop on a signal exits with 128 + the signal's number, as a shell reports
// a process ended by it: 129 SIGHUP, 130 SIGINT, 143 SIGTERM.
inline constexpr int exit_ok = 0, exit_error = 1, exit_usage = 2, exit_wall_limit = 3, exit_interrupted = 130;

}  // namespace fire
