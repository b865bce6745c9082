// An outside user's distributed program (component mpi): the two-sphere collision of main.cpp spread
// over MPI_COMM_WORLD (one rank when started without mpiexec) by tms::distributed, against a plain
// Simulation of the same spheres. Prints one line; exits non-zero unless both give the same bits.
#include <mpi.h>

#include <cstdio>
#include <cstring>

#include <tms/backend/openmp.hpp>
#include <tms/distributed/distributed_simulation.hpp>
#include <tms/tms.hpp>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int same = 0;
  {
    const tms::distributed::Communicator world;
    const double radius = 1e-3, speed = 0.1;
    tms::ParticleSet particles;
    particles.add({-1.0005 * radius, 0, 0}, radius, {speed, 0, 0});
    particles.add({+1.0005 * radius, 0, 0}, radius, {-speed, 0, 0});
    const auto law = tms::HertzMindlin::make(3.8e11, 0.23, 0.5);
    tms::SimulationConfig config;
    config.time_step = 1e-8;
    tms::Simulation<tms::OpenMP, tms::HertzMindlin> one(tms::OpenMP{}, particles, law, {}, config);
    tms::distributed::DistributedSimulation<tms::OpenMP, tms::HertzMindlin> many(world, tms::OpenMP{}, particles, law, {}, config);
    one.run(2000);
    many.run(2000);
    const tms::ParticleSet a = one.particles(), b = many.particles();  // b: on rank 0
    if (world.root()) {
      same = std::memcmp(a.velocity.data(), b.velocity.data(), a.size() * sizeof(tms::Vec3)) == 0 &&
             std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(tms::Vec3)) == 0;
      std::printf("tms %s distributed two-sphere collision on %d rank(s): %s a plain Simulation after %zu steps\n",
                  TMS_VERSION_STRING, world.size(), same ? "the same bits as" : "NOT the bits of", many.step_count());
    }
    same = world.broadcast_value(same);
  }
  MPI_Finalize();
  return same ? 0 : 1;
}
