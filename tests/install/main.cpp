// An outside user's program: two alumina spheres collide head-on on the OpenMP backend. Prints one
// line; exits non-zero if they do not come apart with the velocity the restitution coefficient sets.
#include <cmath>
#include <cstdio>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

int main() {
  const double radius = 1e-3;  // [m]
  const double speed = 0.1;    // approach speed of each sphere [m/s]
  tms::ParticleSet particles;
  particles.add({-1.0005 * radius, 0, 0}, radius, {speed, 0, 0});
  particles.add({+1.0005 * radius, 0, 0}, radius, {-speed, 0, 0});

  // Al2O3 defaults of MODEL.md 3.1: E = 3.8e11 Pa, nu = 0.23; restitution e = 0.5 for a visible bounce.
  const double restitution = 0.5;
  const auto law = tms::HertzMindlin::make(3.8e11, 0.23, restitution);
  tms::SimulationConfig config;
  config.time_step = 1e-8;  // well below the Hertz contact time (~5e-6 s here)
  config.mass_scale = 1.0;
  tms::Simulation<tms::OpenMP, tms::HertzMindlin> sim(tms::OpenMP{}, particles, law, {}, config);
  sim.run(2000);  // 5e-6 s to touch, ~5e-6 s in contact

  const tms::ParticleSet out = sim.particles();
  const double rebound = (out.velocity[1].x - out.velocity[0].x) / (2 * speed);  // separation / approach speed
  std::printf("tms %s two-sphere collision: restitution %.3f (set %.3f) after %zu steps, t = %.2e s\n",
              TMS_VERSION_STRING, rebound, restitution, sim.step_count(), sim.time());
  return std::fabs(rebound - restitution) < 0.05 ? 0 : 1;
}
