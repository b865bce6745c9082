// fire_cli.hpp: tms-fire's command line (CLI11) into fire::Options; main.cpp calls it, and the tests
// check it (tests/cases/test_app_fire.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

#include "fire_options.hpp"

namespace fire {

// Parses the command line into opt. Returns -1 to go on with the run, else the exit code: 0 after
// --help or --version, exit_usage (with CLI11's message) for a bad command line.
inline int parse_command_line(int argc, const char* const* argv, Options& opt) {
  CLI::App app{"tms-fire: fire a green body in a virtual furnace and write the paper's observables.\n"
               "Without a scenario it runs the built-in default: a scaled-down 1350 C instantaneous firing of an\n"
               "Al2O3 cylinder (3002 particles, 300 s of furnace time: 20-40 s on 2 idle cores). See docs/fast_firing.md."};
  app.footer("Output folder: a new run needs a new or empty folder; --overwrite replaces an earlier run there (only its\n"
             "own files); --resume DIR continues it. SIGINT (Ctrl-C), SIGTERM and SIGHUP stop cleanly: outputs and a\n"
             "checkpoint are written, exit code 130, 143 or 129; continue with --resume. Exit codes: 0 done, 1 error,\n"
             "2 scenario or command-line error, 3 wall-time limit.");
  app.add_option("scenario", opt.scenario_file, "scenario file (TOML); keys, defaults and ranges: docs/fast_firing.md");
  app.add_option("--out,-o", opt.out_dir, std::string("output folder, new or empty (default: ") + default_out_dir + ")");
  app.add_flag("--overwrite", opt.overwrite,
               "replace the outputs of an earlier run in the --out folder (only the files tms-fire writes; others stay)");
  app.add_option("--set,-s", opt.sets,
                 "override a scenario key, as that line in the scenario file, e.g. --set furnace.hold_temperature=1523.15 "
                 "(repeatable)")
      ->take_all()
      ->allow_extra_args(false);  // one value per --set, so that a scenario file after it is not taken for one
  app.add_option("--backend", opt.backend, "openmp or cuda (cuda only in a CUDA build)");
  app.add_option("--threads,-j", opt.threads, "OpenMP threads (0: OMP_NUM_THREADS or all cores)");
  app.add_option("--resume", opt.resume_dir, "continue the run in this output folder from its checkpoint");
  app.add_option("--max-wall-time", opt.max_wall_time,
                 "stop cleanly after this many seconds of wall time (outputs and checkpoint written, exit code 3); "
                 "continue with --resume")
      ->check(CLI::Validator(
          [](std::string& v) {
            double s = 0;
            try {
              std::size_t used = 0;
              s = std::stod(v, &used);
              if (used != v.size()) return std::string("'" + v + "' is not a number of seconds");
            } catch (const std::exception&) {
              return std::string("'" + v + "' is not a number of seconds");
            }
            return std::isfinite(s) && s >= 0 ? std::string() : std::string(v + " is not a number of seconds >= 0");
          },
          "SECONDS >= 0"));
  app.add_flag("--dry-run", opt.dry_run,
               "check everything the run checks and print the resolved scenario and the derived numbers; write nothing");
  app.add_flag("--quiet,-q", opt.quiet, "no progress on stderr");
  app.set_version_flag("--version", std::string("tms-fire ") + version);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, *opt.out, *opt.err) == 0 ? 0 : exit_usage;
  }
  return -1;
}

}  // namespace fire
