// tms-fire: fast firing of a powder compact in a virtual furnace (MODEL.md 6-9). The command line
// only; the application is fire_run.hpp (scenario, host) over fire_app.hpp (simulation), and with
// TMS_FIRE_WITH_CUDA also run_cuda.cu (the CUDA path, nvcc). docs/fast_firing.md describes the keys.
//
//   tms-fire [SCENARIO.toml] [--out DIR] [--set section.key=value ...] [--backend openmp|cuda]
//            [--threads N] [--resume DIR] [--max-wall-time S] [--dry-run] [--quiet]
#include <CLI/CLI.hpp>

#include "fire_run.hpp"

int main(int argc, char** argv) {
  fire::Options opt;
  CLI::App app{"tms-fire: fire a green body in a virtual furnace and write the paper's observables.\n"
               "Without a scenario it runs the built-in default: a scaled-down 1350 C instantaneous firing of an\n"
               "Al2O3 cylinder (about 3000 particles, under a minute on 2 cores). See docs/fast_firing.md."};
  app.add_option("scenario", opt.scenario_file, "scenario file (TOML); keys and defaults: docs/fast_firing.md");
  app.add_option("--out,-o", opt.out_dir, "output folder (default: fire-out)");
  app.add_option("--set,-s", opt.sets, "override a scenario key, e.g. --set furnace.hold_temperature=1523.15 (repeatable)")
      ->take_all()
      ->allow_extra_args(false);  // one value per --set, so that a scenario file after it is not taken for one
  app.add_option("--backend", opt.backend, "openmp or cuda (cuda only in a CUDA build)");
  app.add_option("--threads,-j", opt.threads, "OpenMP threads (0: OMP_NUM_THREADS or all cores)");
  app.add_option("--resume", opt.resume_dir, "continue the run in this output folder from its checkpoint");
  app.add_option("--max-wall-time", opt.max_wall_time,
                 "stop cleanly after this many seconds of wall time (outputs and checkpoint written, exit code 3); "
                 "continue with --resume")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--dry-run", opt.dry_run, "print the resolved scenario and the derived numbers, then exit");
  app.add_flag("--quiet,-q", opt.quiet, "no progress on stderr");
  app.set_version_flag("--version", std::string("tms-fire ") + fire::version);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : fire::exit_usage;
  }
  return fire::run(opt);
}
