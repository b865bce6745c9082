// tests/mpi/distributed_cases.hpp: the distributed layer (tms/distributed/) under mpirun with any number
// of ranks (ctest runs it with 1, 2, 3 and 4): every result is compared bit for bit with a plain
// one-rank tms::Simulation on the same backend that each rank also runs. Every case runs on each
// backend of TMS_MPI_TEST_BACKENDS (the drivers: test_distributed.cpp, the host's OpenMP backend and
// the CUDA backend over Thrust's OpenMP system; test_distributed_cuda.cu, the CUDA backend on the GPU).
// Every rank runs every case in the same order (the cases are collective); the checks are made on rank 0
// after the gathers, so a failing check never leaves a rank waiting in a collective.
#pragma once

#include <doctest/doctest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <cstring>
#include <set>
#include <string>
#include <stdexcept>
#include <utility>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/distributed/distributed_simulation.hpp>
#include <tms/tms.hpp>

#include "support/clouds.hpp"
#include "support/green_body.hpp"

#if defined(TMS_MPI_TEST_CUDA)
#include <tms/backend/cuda.hpp>
#include <tms/backend/cuda_device.hpp>
TYPE_TO_STRING_AS(tms::Cuda::name, tms::Cuda);  // "cuda", or "cuda(thrust-omp)" over Thrust's OpenMP system
#endif
TYPE_TO_STRING(tms::OpenMP);

#ifndef TMS_MPI_TEST_BACKENDS
#error "define TMS_MPI_TEST_BACKENDS (the backends the cases run on) before including distributed_cases.hpp"
#endif

namespace {

using tms::distributed::Communicator;
using tms::distributed::DistributedSimulation;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Every state field of two particle sets, bit for bit.
bool same_particles(const tms::ParticleSet& a, const tms::ParticleSet& b) {
  return same_bits(a.position, b.position) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.angular_velocity, b.angular_velocity) && same_bits(a.temperature, b.temperature) &&
         same_bits(a.radius, b.radius) && same_bits(a.flags, b.flags) && same_bits(a.material, b.material);
}

// Contact states member by member (a TmsContact state has padding after its regime byte, which a
// copy need not keep).
bool same_state(const tms::HertzMindlin::State& a, const tms::HertzMindlin::State& b) {
  return same_bits(a.plastic_overlap, b.plastic_overlap) && same_bits(a.tangential_spring, b.tangential_spring);
}
bool same_state(const tms::TmsContact<>::State& a, const tms::TmsContact<>::State& b) {
  return same_state(a.elastic, b.elastic) && a.regime == b.regime;
}

// Where two checkpoints' clocks, particles or contacts (pairs, overlaps and the laws' states) first
// differ in a bit; empty when they are the same.
template <class State>
std::string checkpoint_difference(const tms::Checkpoint<State>& a, const tms::Checkpoint<State>& b) {
  if (!same_particles(a.particles, b.particles)) return "particles differ";
  if (a.steps != b.steps || !same_bits(a.time, b.time)) return "clocks differ";
  if (a.contacts.size() != b.contacts.size())
    return std::to_string(a.contacts.size()) + " against " + std::to_string(b.contacts.size()) + " contacts";
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const auto &x = a.contacts[k], &y = b.contacts[k];
    if (x.i != y.i || x.j != y.j || x.active != y.active) return "contact " + std::to_string(k) + ": another pair";
    if (!same_bits(x.overlap, y.overlap)) return "contact " + std::to_string(k) + ": overlap";
    if (!same_state(x.state, y.state)) return "contact " + std::to_string(k) + ": state";
  }
  return {};
}

// The walls' parts of two checkpoints (every slot's flag, state and action; every wall's motion), and
// two wall reports, bit for bit; empty when they are the same.
template <class State>
std::string wall_difference(const tms::Checkpoint<State>& a, const tms::Checkpoint<State>& b) {
  if (a.wall_contacts.size() != b.wall_contacts.size())
    return std::to_string(a.wall_contacts.size()) + " against " + std::to_string(b.wall_contacts.size()) + " wall contacts";
  for (std::size_t k = 0; k < a.wall_contacts.size(); ++k) {
    const auto &x = a.wall_contacts[k], &y = b.wall_contacts[k];
    const auto &p = x.action, &q = y.action;
    if (x.wall != y.wall || x.particle != y.particle || x.flag != y.flag) return "wall contact " + std::to_string(k) + ": another slot";
    if (!same_state(x.state, y.state)) return "wall contact " + std::to_string(k) + ": state";
    if (!same_bits(p.force, q.force) || !same_bits(p.torque, q.torque) || !same_bits(p.heat, q.heat) ||
        !same_bits(p.normal, q.normal) || !same_bits(p.arm, q.arm) || !same_bits(p.normal_damping, q.normal_damping) ||
        !same_bits(p.tangential_damping, q.tangential_damping))
      return "wall contact " + std::to_string(k) + ": action";
  }
  if (a.walls.size() != b.walls.size()) return "another number of walls";
  for (std::size_t w = 0; w < a.walls.size(); ++w) {
    const tms::WallMotionState &x = a.walls[w], &y = b.walls[w];
    if (!same_bits(x.displacement, y.displacement) || !same_bits(x.velocity, y.velocity) || !same_bits(x.pressure, y.pressure) ||
        !same_bits(x.travel, y.travel) || !same_bits(x.speed, y.speed) || !same_bits(x.load, y.load) ||
        !same_bits(x.speed_change, y.speed_change) || x.chatter != y.chatter)
      return "wall " + std::to_string(w) + ": motion";
  }
  return {};
}
bool same_report(const tms::WallReport& a, const tms::WallReport& b) {
  return a.wall == b.wall && same_bits(a.position, b.position) && same_bits(a.displacement, b.displacement) &&
         same_bits(a.velocity, b.velocity) && same_bits(a.force, b.force) && same_bits(a.torque, b.torque) &&
         same_bits(a.heat_flow, b.heat_flow) && same_bits(a.load, b.load) && same_bits(a.area, b.area) &&
         same_bits(a.pressure, b.pressure) && same_bits(a.target_pressure, b.target_pressure) &&
         same_bits(a.travel, b.travel) && a.contacts == b.contacts;
}

// Which rank owns each global id (on rank 0; empty elsewhere).
template <class D>
std::vector<int> owners(const D& d) {
  std::vector<long long> mine;
  for (std::size_t k = 0; k < d.global_ids().size(); ++k)
    if (d.owned()[k]) mine.push_back(d.global_ids()[k] * 64 + d.communicator().rank());
  const std::vector<long long> all = d.communicator().gather(mine);
  std::vector<int> out(d.communicator().root() ? d.size() : 0, -1);
  for (long long v : all) out[static_cast<std::size_t>(v / 64)] = static_cast<int>(v % 64);
  return out;
}

// The directed pairs (owned particle, listed partner) of every rank, as global ids (on rank 0).
template <class D>
std::set<std::pair<long long, long long>> listed_partners(const D& d) {
  const auto& list = d.local().neighbor_list();
  const auto first = tms::to_host(d.local().backend(), list.first()), second = tms::to_host(d.local().backend(), list.second());
  std::vector<long long> mine;
  for (std::size_t k = 0; k < first.size(); ++k) {
    const long long a = d.global_ids()[first[k]], b = d.global_ids()[second[k]];
    if (d.owned()[first[k]]) mine.push_back(a), mine.push_back(b);
    if (d.owned()[second[k]]) mine.push_back(b), mine.push_back(a);
  }
  const std::vector<long long> all = d.communicator().gather(mine);
  std::set<std::pair<long long, long long>> out;
  for (std::size_t k = 0; k + 1 < all.size(); k += 2) out.insert({all[k], all[k + 1]});
  return out;
}

// The same pairs found by testing every pair, with the list's own cut R_i + R_j + reach + skin.
std::set<std::pair<long long, long long>> brute_force_partners(const tms::ParticleSet& p, double reach, double skin) {
  std::set<std::pair<long long, long long>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + reach + skin;
      if (tms::norm2(p.position[j] - p.position[i]) < cut * cut)
        out.insert({static_cast<long long>(i), static_cast<long long>(j)}), out.insert({static_cast<long long>(j), static_cast<long long>(i)});
    }
  return out;
}

template <class B>
using Cloud = tms::Simulation<B, tms::HertzMindlin>;
template <class B>
using DistributedCloud = DistributedSimulation<B, tms::HertzMindlin>;


tms::SimulationConfig cloud_config() {
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  cfg.skin = 0.1e-4;  // a tenth of the radius: a rebuild, and so a migration, every few tens of steps
  return cfg;
}
const tms::HertzMindlin::Params cloud_law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5);

}  // namespace

TEST_CASE_TEMPLATE("Distributed: a colliding cloud that migrates across every slab boundary gives the one-rank bits", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  // Either balance: by particle count, and by measured cost (the cuts follow this machine's timings,
  // which must change no bit).
  const tms::distributed::Balance balances[] = {tms::distributed::Balance::particles,
                                                tms::distributed::Balance::measured_cost};
  for (const tms::distributed::Balance balance : balances) {
    CAPTURE(static_cast<int>(balance));
    // A cloud whose particles also fall toward its centre (up to 2 m/s at the edge): it collides and
    // packs, and the particles' order along the slab axis is shuffled.
    tms::ParticleSet ps = tms_test::random_cloud(600, 1e-4, 7, 0.45);
    tms::Vec3 centre{};
    for (const tms::Vec3& x : ps.position) centre += (1.0 / static_cast<double>(ps.size())) * x;
    const double half_width = std::cbrt(600 * 4.0 / 3.0 * 3.14159 * 1e-12 / 0.45) / 2;
    for (std::size_t i = 0; i < ps.size(); ++i) ps.velocity[i] -= (2.0 / half_width) * (ps.position[i] - centre);
    Cloud<B> one(B{}, ps, cloud_law, {}, cloud_config());
    tms::distributed::DistributedOptions options;
    options.axis = 0;
    options.balance = balance;
    DistributedCloud<B> many(world, B{}, ps, cloud_law, {}, cloud_config(), options);
    const std::vector<int> start = owners(many);
    std::size_t most_contacts = 0;
    for (int chunk = 0; chunk < 4; ++chunk) {
      one.run(500);
      many.run(500);
      const auto cp = many.checkpoint();
      const double energy = many.kinetic_energy();
      const tms::Vec3 momentum = many.linear_momentum();
      if (world.root()) {
        CHECK(checkpoint_difference(cp, one.checkpoint()) == "");
        CHECK(same_bits(energy, one.kinetic_energy()));
        CHECK(same_bits(momentum, one.linear_momentum()));
        most_contacts = std::max(most_contacts, cp.contacts.size());
      }
    }
    const std::vector<int> end = owners(many);
    const long long redistributions = world.sum(static_cast<long long>(many.stats().redistributions));
    const long long arrived = world.sum(static_cast<long long>(many.stats().arrived));
    if (world.root()) {
      MESSAGE(world.size() << " ranks: " << redistributions / world.size() << " decompositions, " << arrived
                           << " particles changed owner, at most " << most_contacts << " live contacts");
      CHECK(most_contacts > 200);  // a colliding cloud: the contacts' tangential springs travel with their pairs
      CHECK(redistributions / world.size() > 20);
      // Particles crossed every boundary (from a slab at or below it to one above, or back).
      for (int b = 0; b + 1 < world.size(); ++b) {
        std::size_t crossed = 0;
        for (std::size_t g = 0; g < start.size(); ++g) crossed += (start[g] <= b) != (end[g] <= b);
        CHECK_MESSAGE(crossed > 0, "no particle crossed the boundary between ranks " << b << " and " << b + 1);
      }
      if (world.size() > 1) CHECK(arrived > 0);
    }
    const long long weight = world.sum(many.stats().cost_weight);
    if (world.root()) {
      if (balance == tms::distributed::Balance::particles) CHECK(weight == world.size());
      else CHECK(weight > world.size());  // measured: about 1024 a rank
    }
  }
}

TEST_CASE("Distributed: slabs balanced by an integer weight hold equal shares of the summed weight") {
  const Communicator world;
  // Rank r holds 100 particles at r * 100 + k (k = 0..99) along y, each weighing 3 r + 1.
  std::vector<double> mine;
  for (int k = 0; k < 100; ++k) mine.push_back(world.rank() * 100.0 + k);
  const long long weight = 3LL * world.rank() + 1;
  const auto slabs = tms::distributed::SlabDecomposition::balanced(world, 1, mine, 0.5, weight);
  REQUIRE(slabs.ranks() == world.size());
  long long total = 0;
  for (int r = 0; r < world.size(); ++r) total += 100LL * (3LL * r + 1);
  // The weight below each cut reaches its share (k + 1) total / ranks, and would not without the last
  // particle below it: the cut sits just above the particle where the running sum crosses the share.
  for (int k = 0; k + 1 < world.size(); ++k) {
    long long below = 0, last = 0;
    for (int r = 0; r < world.size(); ++r)
      for (int j = 0; j < 100; ++j)
        if (r * 100.0 + j < slabs.cuts()[k]) below += 3LL * r + 1, last = 3LL * r + 1;
    const long long share = (k + 1LL) * total / world.size();
    CHECK(below >= share);
    CHECK(below - last < share);
  }
  // By count (weight 1): every slab 100 particles, the cuts between the ranks' blocks.
  const auto even = tms::distributed::SlabDecomposition::balanced(world, 1, mine, 0.5);
  for (int k = 0; k + 1 < world.size(); ++k) {
    CHECK(even.cuts()[k] > (k + 1) * 100.0 - 1.0);
    CHECK(even.cuts()[k] <= (k + 1) * 100.0);
  }
  CHECK_THROWS_AS(tms::distributed::SlabDecomposition::balanced(world, 1, mine, 0.5, 0), std::invalid_argument);
  // The measured cost's weight: rank r computed for r + 1 s over 100 particles, so its particles weigh
  // 1024 (r + 1) / mean(r + 1) = 2048 (r + 1) / (R + 1); before anything is measured, 1.
  const int R = world.size(), r = world.rank();
  CHECK(tms::distributed::measured_cost_weight(world, r + 1.0, 100) == std::llround(2048.0 * (r + 1) / (R + 1)));
  CHECK(tms::distributed::measured_cost_weight(world, 0.0, 100) == 1);
}

TEST_CASE_TEMPLATE("Distributed: the ghosts and the distributed neighbour list equal a brute-force pair list", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  const tms::ParticleSet ps = tms_test::random_cloud(400, 1e-4, 11, 0.35);
  DistributedCloud<B> many(world, B{}, ps, cloud_law, {}, cloud_config());
  for (int round = 0; round < 2; ++round) {
    // Right after a decomposition the list is built at the current positions.
    const auto listed = listed_partners(many);
    const tms::ParticleSet now = many.particles();
    if (world.root()) {
      const auto expected = brute_force_partners(now, many.local().interaction_reach(), many.config().skin);
      CHECK(expected.size() > 100);
      CHECK(listed == expected);  // every owned particle meets every partner on its own rank
    }
    many.run(300);
    many.redistribute();
  }
  const long long ghosts = world.sum(static_cast<long long>(many.stats().ghosts));
  if (world.root() && world.size() > 1) CHECK(ghosts > 0);
}

TEST_CASE_TEMPLATE("Distributed: a short TMS firing with conduction, radiation and convection gives the one-rank bits", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;
  using Firing = tms::Simulation<B, Law, Heat>;
  const Law::Params law = Law::make();
  const double T_min = law.selector.minimum_temperature;
  const tms::ParticleSet ps = tms_test::green_body_across_t_min<tms::OpenMP>(T_min, 500, 3);
  const Heat::Params heat = tms_test::paper_sample_heat<Heat>();
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;
  cfg.skin = 2e-12;  // far below the default: the sintering moves particles past half of it, so ranks migrate
  double volume = 0, heat_weighted = 0;  // the starting volume-weighted mean temperature
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double v = ps.radius[i] * ps.radius[i] * ps.radius[i];
    volume += v;
    heat_weighted += v * ps.temperature[i];
  }
  Firing one(B{}, ps, law, heat, cfg);
  DistributedSimulation<B, Law, Heat> many(world, B{}, ps, law, heat, cfg);
  const auto furnace = [T_min](double t) { return T_min + 200.0 * t; };  // a ramp from T_min [K]
  one.set_environment(furnace);
  many.set_environment(furnace);
  one.run(300);
  many.run(300);
  const auto cp = many.checkpoint();
  const double heat_content = many.total_heat_content();
  const auto gathered = many.gather(/*with_contacts=*/true);
  const long long redistributions = world.sum(static_cast<long long>(many.stats().redistributions));
  if (world.root()) {
    CHECK(checkpoint_difference(cp, one.checkpoint()) == "");
    CHECK(same_bits(heat_content, one.total_heat_content()));
    // The contact observers over the gathered contacts (a list of the touching and live pairs only, not
    // the one-rank list): the one-rank bits.
    const tms::ContactSums cs = tms::contact_sums(*gathered), cs1 = tms::contact_sums(one);
    CHECK(cs.contacts == cs1.contacts);
    CHECK(same_bits(cs.neck_ratio_sum, cs1.neck_ratio_sum));
    CHECK(same_bits(cs.neck_ratio_squared_sum, cs1.neck_ratio_squared_sum));
    CHECK(cs.regimes.sintering == cs1.regimes.sintering);
    CHECK(cs.regimes.elastic == cs1.regimes.elastic);
    const tms::SampleDimensions d = tms::sample_dimensions(one);
    CHECK(same_bits(tms::probe_lens_volume(*gathered, d.centre, 0.3 * d.diameter), tms::probe_lens_volume(one, d.centre, 0.3 * d.diameter)));
    const tms::ParticleSet p1 = one.particles();
    const auto recs1 = one.contacts();
    CHECK(gathered->contacts().size() <= recs1.size());  // the one-rank list may hold pairs that do not touch too
    const tms::NeckStatistics n = tms::neck_statistics(p1, gathered->contacts()), n1 = tms::neck_statistics(p1, recs1);
    CHECK(same_bits(n.mean_neck_ratio, n1.mean_neck_ratio));
    CHECK(same_bits(tms::particle_neck_ratios(p1, gathered->contacts()), tms::particle_neck_ratios(p1, recs1)));
    CHECK(same_bits(tms::coordination_numbers(p1.size(), gathered->contacts()), tms::coordination_numbers(p1.size(), recs1)));
    // The observers' reductions over the gathered system: the one-rank bits.
    const tms::TemperatureSums T = tms::temperature_sums(*gathered), T1 = tms::temperature_sums(one);
    CHECK(same_bits(T.mean, T1.mean));
    CHECK(same_bits(T.outer_mean, T1.outer_mean));
    // The last step's outputs (heat flow, force) travel too.
    CHECK(same_bits(tms::to_host(gathered->backend(), gathered->arrays().heat_flow), tms::to_host(one.backend(), one.arrays().heat_flow)));
    CHECK(same_bits(tms::to_host(gathered->backend(), gathered->arrays().force), tms::to_host(one.backend(), one.arrays().force)));
    const tms::RegimeCounts regimes = tms::count_regimes(one.contacts());
    MESSAGE(world.size() << " ranks: " << redistributions / world.size() << " decompositions; contacts "
                         << regimes.elastic << " elastic, " << regimes.sintering + regimes.sintering_repulsion
                         << " sintering; mean temperature " << T.mean << " K");
    CHECK(regimes.elastic > 50);
    CHECK(regimes.sintering + regimes.sintering_repulsion > 50);
    CHECK(redistributions / world.size() > 1);
    CHECK(T.mean > heat_weighted / volume + 1.0);  // the furnace heats the body
  }
}

TEST_CASE_TEMPLATE("Distributed: heat on its own clock (tms::HeatSubsteps) takes the one-rank sub-steps and gives the one-rank bits", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;
  using Firing = tms::Simulation<B, Law, Heat, tms::HeatSubsteps<32>>;
  const Law::Params law = Law::make();
  const double T_min = law.selector.minimum_temperature;
  const tms::ParticleSet ps = tms_test::green_body_across_t_min<tms::OpenMP>(T_min, 500, 3);
  Heat::Params heat = tms_test::paper_sample_heat<Heat>();
  // Conduction 20 and radiation 100 times the paper sample's, and a furnace at 2.5 T_min from 0.1 s to
  // 0.2 s: the outer particles' linearised radiation conductance (bounded over [T, T_env]) takes the heat
  // limit min C/sum G below dt, so the steps go from one sub-step (taken whole, in the pass that finds
  // the limit) to several, and back to one (found by the limit's own pass after a sub-stepped step).
  heat.mechanism<tms::Conduction>().length_scaling *= 20;
  heat.mechanism<tms::Radiation>().area_scaling *= 100;
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;
  cfg.skin = 2e-12;  // the sintering moves particles past half of it: ranks migrate between sub-stepped steps
  Firing one(B{}, ps, law, heat, cfg);
  DistributedSimulation<B, Law, Heat, tms::HeatSubsteps<32>> many(world, B{}, ps, law, heat, cfg);
  const auto furnace = [T_min](double t) { return t >= 0.1 && t < 0.2 ? 2.5 * T_min : T_min; };
  one.set_environment(furnace);
  many.set_environment(furnace);
  std::size_t single = 0;  // steps of one sub-step
  for (int k = 0; k < 300; ++k) {
    one.step();
    many.step();
    single += one.heat_substeps().last == 1;
    CHECK(many.heat_substeps().last == one.heat_substeps().last);  // every rank: the one-rank count
  }
  const auto cp = many.checkpoint();
  const double heat_content = many.total_heat_content();
  const auto gathered = many.gather();
  const long long redistributions = world.sum(static_cast<long long>(many.stats().redistributions));
  const tms::HeatSubstepStats h = many.heat_substeps(), h1 = one.heat_substeps();
  CHECK(h.most == h1.most);
  CHECK(h.substeps == h1.substeps);
  CHECK(same_bits(h.last_limit, h1.last_limit));
  if (world.root()) {
    MESSAGE(world.size() << " ranks: " << redistributions / world.size() << " decompositions; heat sub-steps: "
                         << single << " steps of one, at most " << h1.most << ", " << h1.mean() << " per step");
    CHECK(h1.most >= 2);         // sub-stepping really takes several sub-steps...
    CHECK(300 - single > 50);   // ... in many steps ...
    CHECK(single > 100);        // ... between steps of one
    CHECK(h1.last == 1);
    CHECK(redistributions / world.size() > 1);
    CHECK(checkpoint_difference(cp, one.checkpoint()) == "");
    CHECK(same_bits(heat_content, one.total_heat_content()));
    CHECK(same_bits(tms::to_host(gathered->backend(), gathered->arrays().heat_flow), tms::to_host(one.backend(), one.arrays().heat_flow)));
    CHECK(same_bits(tms::to_host(gathered->backend(), gathered->arrays().conductivity), tms::to_host(one.backend(), one.arrays().conductivity)));
  }
}

TEST_CASE_TEMPLATE("Distributed: a firing on an isothermal substrate under a punch gives the one-rank bits, wall reports included", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;
  using Walls = tms::Walls<tms::Plane, tms::Disc>;
  using Fired = tms::Simulation<B, Law, Heat, tms::Materials<2>, tms::HeatSubsteps<32>, Walls>;
  using Many = DistributedSimulation<B, Law, Heat, tms::Materials<2>, tms::HeatSubsteps<32>, Walls>;
  const Law::Params law = Law::make();
  const double T_min = law.selector.minimum_temperature;
  const tms::ParticleSet ps = tms_test::green_body_across_t_min<tms::OpenMP>(T_min, 500, 3);
  // The floor 1 % of a radius into the lowest particles, isothermal at T_min - 100 K (they stay below
  // T_min: elastic contacts, whose tangential springs must travel with their particles); a disc punch as
  // far into the highest (sintering to them), to hold 30 MPa.
  double bottom = HUGE_VAL, top = -HUGE_VAL, width = 0, R = ps.radius[0];
  for (std::size_t i = 0; i < ps.size(); ++i) {
    bottom = std::min(bottom, ps.position[i].z - ps.radius[i]);
    top = std::max(top, ps.position[i].z + ps.radius[i]);
    width = std::max(width, std::hypot(ps.position[i].x, ps.position[i].y) + ps.radius[i]);
  }
  typename Fired::wall_set_type walls;
  walls.add(tms::Plane{{0, 0, bottom + 0.01 * R}, {0, 0, 1}}, {}, 1, tms::WallThermal::isothermal(T_min - 100, 30.0));
  walls.add(tms::Disc{{0, 0, top - 0.01 * R}, {0, 0, -1}, 1.2 * width},
            tms::WallMotion::pressure_controlled({.pressure = 30e6, .approach_speed = 1e-8, .mass = 5000}), 1);
  const auto laws = tms::PairTable<Law::Params, 2>::mixed([&](int, int) { return law; });
  Heat::Params heat = tms_test::paper_sample_heat<Heat>();
  heat.mechanism<tms::Conduction>().length_scaling *= 40;  // two sub-steps a step: the walls' heat sub-stepped too
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;
  cfg.material_densities = {3950, 3950};
  cfg.skin = 2e-12;
  Fired one(B{}, ps, laws, heat, cfg, walls);
  // Slabs across the walls (along x): every rank's particles touch both, so each wall's sums mix ranks.
  Many many(world, B{}, ps, laws, heat, cfg, walls, {/*axis=*/0});
  const auto furnace = [T_min](double t) { return T_min + 200.0 * t; };
  one.set_environment(furnace);
  many.set_environment(furnace);
  for (int chunk = 0; chunk < 3; ++chunk) {
    one.run(100);
    many.run(100);
    const auto reports = many.wall_reports();
    const auto cp = many.checkpoint();
    for (int w = 0; w < 2; ++w) CHECK(same_report(reports[static_cast<std::size_t>(w)], one.walls().report(w)));
    CHECK(same_bits(many.walls().set().template of<tms::Disc>()[0].shape.centre, one.walls().set().template of<tms::Disc>()[0].shape.centre));
    if (world.root()) {
      CHECK(checkpoint_difference(cp, one.checkpoint()) == "");
      CHECK(wall_difference(cp, one.checkpoint()) == "");
    }
  }
  const tms::WallReport floor = one.walls().report(0), punch = one.walls().report(1);
  const long long redistributions = world.sum(static_cast<long long>(many.stats().redistributions));
  if (world.root()) {
    MESSAGE(world.size() << " ranks: " << redistributions / world.size() << " decompositions; floor: " << floor.contacts
                         << " contacts, " << floor.heat_flow << " W in; punch: " << punch.contacts << " contacts, load "
                         << punch.load << " N (P A = " << punch.target_pressure * punch.area << " N), travel " << punch.travel
                         << " m; heat sub-steps at most " << one.heat_substeps().most);
    CHECK(floor.contacts > 20);
    CHECK(punch.contacts > 20);
    CHECK(floor.heat_flow > 0);  // the floor, colder than the body's lower half, cools it
    CHECK(punch.travel != 0);   // the punch moves
    CHECK(one.heat_substeps().most > 1);
    CHECK(redistributions / world.size() > 1);
  }
}

TEST_CASE_TEMPLATE("Distributed: a checkpoint restarts bit-identically on another number of ranks", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  const tms::ParticleSet ps = tms_test::random_cloud(400, 1e-4, 19, 0.35);
  Cloud<B> one(B{}, ps, cloud_law, {}, cloud_config());
  one.run(400);
  const auto half_way = one.checkpoint();
  one.run(400);
  // A one-rank checkpoint continued on every rank of the world...
  DistributedCloud<B> resumed(world, B{}, half_way, cloud_law, {}, cloud_config());
  resumed.run(400);
  const auto resumed_cp = resumed.checkpoint();
  if (world.root()) CHECK(checkpoint_difference(resumed_cp, one.checkpoint()) == "");
  // ... and a checkpoint taken on all ranks continued on one rank fewer.
  DistributedCloud<B> first(world, B{}, ps, cloud_law, {}, cloud_config());
  first.run(400);
  const auto taken = first.checkpoint();
  const int fewer = world.size() > 1 ? world.size() - 1 : 1;
  MPI_Comm sub = MPI_COMM_NULL;
  MPI_Comm_split(MPI_COMM_WORLD, world.rank() < fewer ? 0 : MPI_UNDEFINED, world.rank(), &sub);
  if (sub != MPI_COMM_NULL) {
    const Communicator part(sub);
    DistributedCloud<B> second(part, B{}, taken, cloud_law, {}, cloud_config());
    second.run(400);
    const auto second_cp = second.checkpoint();
    if (part.root()) {
      CHECK(part.size() == fewer);
      CHECK(checkpoint_difference(taken, half_way) == "");
      CHECK(checkpoint_difference(second_cp, one.checkpoint()) == "");
    }
    MPI_Comm_free(&sub);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

TEST_CASE_TEMPLATE("Distributed: a failure on one rank inside a sub-stepped step stops every rank with its message", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;
  const Law::Params law = Law::make();
  const double T_min = law.selector.minimum_temperature;
  const tms::ParticleSet ps = tms_test::green_body_across_t_min<tms::OpenMP>(T_min, 500, 3);
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;
  DistributedSimulation<B, Law, Heat, tms::HeatSubsteps<32>> many(world, B{}, ps, law,
                                                                            tms_test::paper_sample_heat<Heat>(), cfg);
  // The furnace program fails on the last rank only, at the start of step 5 (before the step's first
  // collective, the sub-step limit's reduction, which the other ranks wait in).
  const int failing = world.size() - 1;
  many.set_environment([&](double t) {
    if (world.rank() == failing && t > 4.5e-3) throw std::runtime_error("furnace program broken");
    return T_min;
  });
  std::string message;
  try {
    many.run(10);
  } catch (const std::exception& e) {
    message = e.what();
  }
  CHECK(many.step_count() == 5);  // every rank stopped in the same step
  CHECK(message.find("furnace program broken") != std::string::npos);
  if (world.size() > 1 && world.rank() != failing) CHECK(message.find("rank " + std::to_string(failing) + " stopped") != std::string::npos);
}

TEST_CASE_TEMPLATE("Distributed: bad input on one rank stops every rank with its message", B, TMS_MPI_TEST_BACKENDS) {
  const Communicator world;
  tms::ParticleSet ps = tms_test::random_cloud(100, 1e-4, 23, 0.3);
  ps.radius[57] = -1e-4;
  bool thrown = false;
  std::string message;
  try {
    DistributedCloud<B> many(world, B{}, ps, cloud_law, {}, cloud_config());
  } catch (const std::exception& e) {
    thrown = true;
    message = e.what();
  }
  CHECK(thrown);  // on every rank: none is left waiting
  CHECK(message.find("particle 57 has radius") != std::string::npos);
}

TEST_CASE("Distributed: node_rank numbers the ranks of a node 0, 1, ... and gather_text collects every rank's text in order") {
  const Communicator world;
  const tms::distributed::NodeRank node = tms::distributed::node_rank(world);
  const std::vector<std::string> texts =
      tms::distributed::gather_text(world, std::to_string(node.rank) + "/" + std::to_string(node.size) + "@" + node.host);
  const std::vector<std::string> ranks = tms::distributed::gather_text(world, std::string(static_cast<std::size_t>(world.rank()), 'x'));
  CHECK(node.size >= 1);
  CHECK(!node.host.empty());
  if (world.root()) {
    REQUIRE(texts.size() == static_cast<std::size_t>(world.size()));
    REQUIRE(ranks.size() == texts.size());
    std::set<std::string> hosts;
    std::vector<int> seen;
    for (std::size_t r = 0; r < texts.size(); ++r) {
      CHECK(ranks[r] == std::string(r, 'x'));  // rank r's text at r, the empty one of rank 0 included
      const std::size_t slash = texts[r].find('/'), at = texts[r].find('@');
      seen.push_back(std::stoi(texts[r].substr(0, slash)));
      CHECK(std::stoi(texts[r].substr(slash + 1, at - slash - 1)) == world.size());  // the tests run on one node
      hosts.insert(texts[r].substr(at + 1));
    }
    CHECK(hosts.size() == 1);
    for (std::size_t r = 0; r < seen.size(); ++r) CHECK(seen[r] == static_cast<int>(r));  // in rank order on one node
  }
}

namespace tms_test {

// The MPI suite's main: MPI, then (with the CUDA backend) each rank's GPU, chosen from its rank on its
// node and listed by rank 0, then every case; the exit code is the worst rank's (2: a rank has no GPU).
inline int run_distributed_cases(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, failed = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
#if defined(TMS_MPI_TEST_CUDA)
  {
    const Communicator world;
    const tms::distributed::NodeRank node = tms::distributed::node_rank(world);
    std::string mine;
    const std::exception_ptr error = tms::distributed::attempt([&] {
      try {
        mine = node.host + ": " + tms::select_cuda_device(node.rank).describe();
      } catch (const std::exception& e) {
        throw std::runtime_error("rank " + std::to_string(rank) + " on " + node.host + ": " + e.what());
      }
    });
    const std::vector<std::string> devices = tms::distributed::gather_text(world, mine);
    try {
      tms::distributed::settle(world, error, 0);
    } catch (const std::exception& e) {
      if (rank == 0) std::fprintf(stderr, "tms_tests_mpi: %s\n", e.what());
      MPI_Finalize();
      return 2;
    }
    for (std::size_t r = 0; r < devices.size(); ++r)
      std::printf("tms_tests_mpi: rank %zu on %s\n", r, devices[r].c_str());
  }
#endif
  doctest::Context context(argc, argv);
  if (rank != 0) context.setOption("minimal", true);  // rank 0 reports; the others only their failures
  failed = context.run();
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}

}  // namespace tms_test
