// run_cuda.cu: tms-fire's simulation part on the CUDA backend (nvcc). Only fire_app.hpp, which has no
// toml++ (toml++ does not compile under nvcc 13); the scenario arrives resolved from main.cpp's TU.
// Built with MPI too (TMS_FIRE_WITH_MPI), every rank runs on its own GPU: device (rank on its node) modulo
// (the GPUs it sees), staged through the host for MPI (docs/distributed.md).
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <vector>

#include <tms/backend/cuda.hpp>
#include <tms/backend/cuda_device.hpp>

#include "fire_app.hpp"
#include "run_cuda.hpp"

namespace fire {

namespace {

#if defined(TMS_FIRE_WITH_MPI)
// Every rank's GPU, chosen by every rank at once; rank 0 lists them ("rank r on HOST: GPU i of n (...)")
// and, if some rank has none, throws tms::ScenarioError naming each such rank and its host (the others
// return false and wait for rank 0's quit). Collective.
bool choose_gpus(const Options& opt) {
  const tms::distributed::NodeRank node = tms::distributed::node_rank(mpi::world());
  std::string device, error;
  try {
    device = node.host + ": " + tms::select_cuda_device(node.rank).describe();
  } catch (const std::exception& e) {
    error = e.what();
  }
  const std::vector<std::string> devices = tms::distributed::gather_text(mpi::world(), device);
  const std::vector<std::string> errors = tms::distributed::gather_text(mpi::world(), error.empty() ? "" : node.host + ": " + error);
  std::string failures;
  for (std::size_t r = 0; r < errors.size(); ++r)
    if (!errors[r].empty()) failures += (failures.empty() ? "" : "; ") + ("rank " + std::to_string(r) + " on " + errors[r]);
  if (mpi::world().broadcast_value(failures.empty() ? 0 : 1) == 0) {
    if (mpi::root() && !opt.quiet)
      for (std::size_t r = 0; r < devices.size(); ++r) *opt.err << "tms-fire: rank " << r << " on " << devices[r] << "\n";
    return true;
  }
  if (!mpi::root()) return false;
  throw tms::ScenarioError("--backend cuda: " + failures + ". Every rank needs a GPU it can use (one per rank: the rank on its "
                           "node modulo the GPUs it sees); run on GPU nodes only, or use --backend openmp");
}
#else
// A clear message instead of a failure deep in the first kernel launch or allocation.
void require_gpu() {
  try {
    (void)tms::select_cuda_device(0);  // device 0, CUDA's default: the checks and the CUDA runtime's words
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("--backend cuda: ") + e.what() +
                             "; run on a machine with an NVIDIA GPU and driver, or use --backend openmp");
  }
}
#endif

}  // namespace

int run_cuda(const Options& opt, const tms::Scenario& sc, const std::string& resolved) {
#if defined(TMS_FIRE_WITH_MPI)
  if (!opt.dry_run) (void)choose_gpus(opt);  // the dry run never touches the GPU
#else
  if (!opt.dry_run) require_gpu();  // the dry run never touches the GPU
#endif
  return run_backend(tms::Cuda{}, opt, sc, resolved);
}

#if defined(TMS_FIRE_WITH_MPI)
int serve_cuda(const Options& opt, const tms::Scenario& sc) {
  if (!opt.dry_run && !choose_gpus(opt)) return mpi::wait_for_quit();
  return with_model(sc, [&]<class Props, int Powders, bool WithWalls>() {
    return serve_with<tms::Cuda, Props, Powders, WithWalls>(tms::Cuda{}, opt, sc);
  });
}
#endif

}  // namespace fire
