// tms-fire: fast firing of a powder compact in a virtual furnace (MODEL.md 6-9). The command line
// only (fire_cli.hpp); the application is fire_run.hpp (scenario, host) over fire_app.hpp (simulation),
// and with TMS_FIRE_WITH_CUDA also run_cuda.cu (the CUDA path, nvcc). docs/fast_firing.md describes the keys.
//
//   tms-fire [SCENARIO.toml] [--out DIR] [--set section.key=value ...] [--backend openmp|cuda]
//            [--threads N] [--resume DIR] [--max-wall-time S] [--dry-run] [--quiet]
#include "fire_cli.hpp"
#include "fire_run.hpp"

int main(int argc, char** argv) {
  fire::Options opt;
  if (const int code = fire::parse_command_line(argc, argv, opt); code >= 0) return code;
  return fire::run(opt);
}
