// tms-fire: fast firing of a powder compact in a virtual furnace (MODEL.md 6-9). The command line
// only (fire_cli.hpp); the application is fire_run.hpp (scenario, host) over fire_app.hpp (simulation),
// and with TMS_FIRE_WITH_CUDA also run_cuda.cu (the CUDA path, nvcc). docs/fast_firing.md describes the keys.
// Built with TMS_FIRE_WITH_MPI (TMS_ENABLE_MPI), it runs under mpirun on any number of ranks with the
// same results (fire_mpi.hpp); only rank 0 prints.
//
//   tms-fire [SCENARIO.toml] [--out DIR] [--set section.key=value ...] [--backend openmp|cuda]
//            [--threads N] [--resume DIR] [--max-wall-time S] [--dry-run] [--quiet]
#include "fire_cli.hpp"
#include "fire_run.hpp"

#if defined(TMS_FIRE_WITH_MPI)
#include <mpi.h>

#include <ostream>
#include <streambuf>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  struct : std::streambuf {
    int overflow(int c) override { return c; }
  } discard;
  std::ostream silent(&discard);
  fire::Options opt;
  if (rank != 0) opt.out = opt.err = &silent;  // every rank parses the same command line; rank 0 speaks
  int code = fire::parse_command_line(argc, argv, opt);
  if (code < 0) code = fire::run(opt);
  MPI_Finalize();
  return code;
}
#else
int main(int argc, char** argv) {
  fire::Options opt;
  if (const int code = fire::parse_command_line(argc, argv, opt); code >= 0) return code;
  return fire::run(opt);
}
#endif
