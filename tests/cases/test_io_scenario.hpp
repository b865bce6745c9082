// Scenario files (tms/io/scenario.hpp): defaults are MODEL.md's, round trip through the resolved TOML,
// --set overrides, and every kind of bad input gives a message that names file, key, value and range.
// Also the atomic writer, the VTU/PVD text and the checkpoint file (header, checksum, bit-exact).
#pragma once

#if !defined(__CUDACC__) && __has_include(<toml++/toml.h>)

#include <doctest/doctest.h>
#include <sstream>
#include <fstream>

#include "support/approx.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

#include <tms/contact/tms_law.hpp>
#include <tms/io/atomic_file.hpp>
#include <tms/io/checkpoint.hpp>
#include <tms/io/scenario.hpp>
#include <tms/io/scenario_toml.hpp>
#include <tms/io/vtk.hpp>

namespace tms_test_io {

inline std::filesystem::path temp_dir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / ("tms-test-io-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string error_of(const std::filesystem::path& file, const std::string& text) {
  tms::write_file_atomic(file, text);
  try {
    (void)tms::read_scenario(file);
  } catch (const tms::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tms_test_io

TEST_CASE("scenario: MODEL.md defaults and an exact round trip through the resolved TOML") {
  const tms::Scenario s;
  CHECK(s.sample.diameter == 22e-6);
  CHECK(s.sample.radius_scale == 1.015);
  CHECK(s.material.youngs_modulus == 3.8e11);
  CHECK(s.sintering.minimum_temperature == 1373.15);
  CHECK(s.sintering.alpha == 4.5);
  CHECK(s.heat.stefan_boltzmann == 5.670374419e-8);
  CHECK(s.scaling.mass_scale == 1.8e19);
  CHECK(s.time.time_step == 1e-3);
  CHECK(s.total_time() == 1200.0);
  // the paper's similarity factors (MODEL.md 5): 22 um for 20 mm
  CHECK(s.area_scaling() == tms_test::rel(1.1e-3).epsilon(1e-12));
  CHECK(s.length_scaling() == tms_test::rel(1.21e-6).epsilon(1e-12));

  tms::Scenario t = s;
  t.furnace.heating_rate = 250;
  t.time.time_step = 0.1 / 3.0;  // not representable in few digits: shortest round-trip printing
  t.output.profile_times = {1.5, 2.0 / 3.0};  // whole steps of time_step (validate_scenario)
  t.sample.source = "file";
  t.sample.file = "a \"quoted\" name.csv";
  const auto dir = tms_test_io::temp_dir("roundtrip");
  tms::write_file_atomic(dir / "s.toml", tms::scenario_to_toml(t));
  tms::Scenario u = tms::read_scenario(dir / "s.toml");
  CHECK(u.time.time_step == t.time.time_step);
  CHECK(u.output.profile_times == t.output.profile_times);
  CHECK(u.sample.file == (dir / t.sample.file).lexically_normal().string());  // relative to the scenario
  CHECK(u.ramp_time() == tms_test::rel((1623.15 - 298.15) / 250));
  u.sample.file.clear();
  t.sample.file.clear();
  CHECK(tms::scenario_to_toml(u) == tms::scenario_to_toml(t));
}

TEST_CASE("scenario: --set overrides use the same names and checks") {
  tms::Scenario s;
  tms::apply_override(s, "furnace.hold_temperature=1523.15");
  CHECK(s.furnace.hold_temperature == 1523.15);
  tms::apply_override(s, "sample.seed = 42");
  CHECK(s.sample.seed == 42);
  tms::apply_override(s, "sample.outer_layer=shell");  // a bare word is a string
  CHECK(s.sample.outer_layer == "shell");
  tms::apply_override(s, "output.profile_times=[10, 20.5]");
  CHECK(s.output.profile_times == std::vector<double>{10, 20.5});
  tms::apply_override(s, "heat.emissivity=1");  // an integer for a number
  CHECK(s.heat.emissivity == 1.0);
  auto msg = [&](const char* a) {
    try {
      tms::apply_override(s, a);
    } catch (const tms::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(msg("furnace.hold_temprature=3").find("did you mean furnace.hold_temperature") != std::string::npos);
  CHECK(msg("furnace.hold_temperature=-3").find("out of range; allowed: (0.0, 2323.15] K") != std::string::npos);
  CHECK(msg("heat.emissivity=1.5").find("[heat] emissivity = 1.5 is out of range; allowed: [0.0, 1.0]") != std::string::npos);
  CHECK(msg("sample.source=fil").find("one of \"generate\" or \"file\"") != std::string::npos);
  CHECK(msg("output.plots=1").find("wrong type") != std::string::npos);
  CHECK(msg("time.time_step=nan").find("out of range") != std::string::npos);
  CHECK(msg("nonsense").find("expected section.key=value") != std::string::npos);
  CHECK(msg("furnce.hold_time=1").find("did you mean [furnace]") != std::string::npos);
}

TEST_CASE("scenario: bad files name the file, the line, the key, the value and the range") {
  const auto dir = tms_test_io::temp_dir("bad");
  const auto f = dir / "bad.toml";
  using tms_test_io::error_of;
  std::string e = error_of(f, "[sampl]\ndiameter = 1e-5\n");
  CHECK(e.find(f.string() + ":1: unknown section [sampl]; did you mean [sample]?") != std::string::npos);
  e = error_of(f, "[sample]\ndiameter = 1e-5\ndiamter = 2e-5\n");
  CHECK(e.find(":3: unknown key 'diamter' in [sample]; did you mean sample.diameter?") != std::string::npos);
  e = error_of(f, "[sample]\nradius_scale = 1.5\n");
  CHECK(e.find(":2: [sample] radius_scale = 1.5 is out of range; allowed: [1.0, 1.2]") != std::string::npos);
  e = error_of(f, "[sample]\nseed = 'x'\n");
  CHECK(e.find("seed = 'x' has the wrong type; expected an integer") != std::string::npos);
  e = error_of(f, "[time]\ntime_step = \n");
  CHECK(e.find(":2:") != std::string::npos);
  CHECK(e.find("TOML syntax error") != std::string::npos);
  e = error_of(f, "title = 'x'\n");
  CHECK(e.find("unknown top-level key 'title'") != std::string::npos);
  e = error_of(f, "[heat]\nlambda_min = 0.06\nlambda_max = 0.05\n");
  CHECK(e.find("lambda_max = 0.05 must be >= lambda_min = 0.06") != std::string::npos);
  e = error_of(f, "[sample]\nsource = 'file'\n");
  CHECK(e.find("needs [sample] file") != std::string::npos);
  e = error_of(f, "[furnace]\nhold_time = 0.0\n");
  CHECK(e.find("the run is empty") != std::string::npos);
  try {
    (void)tms::read_scenario(dir / "missing.toml");
    CHECK(false);
  } catch (const tms::ScenarioError& x) {
    CHECK(std::string(x.what()).find("no such file") != std::string::npos);
  }
}

TEST_CASE("scenario: the reference table lists every key once") {
  const std::string table = tms::scenario_reference_table();
  tms::Scenario s;
  int keys = 0;
  tms::visit_fields(s, [&](const tms::detail::ScenarioField& f) {
    ++keys;
    CHECK(table.find(std::string("`") + f.section + "." + f.key + "`") != std::string::npos);
  });
  CHECK(keys > 50);
}

TEST_CASE("atomic files: complete or absent, never partial") {
  const auto dir = tms_test_io::temp_dir("atomic");
  tms::write_file_atomic(dir / "a.txt", "first");
  tms::write_file_atomic(dir / "a.txt", "second");
  CHECK(tms::read_file(dir / "a.txt") == "second");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++files;
  CHECK(files == 1);  // no temporaries left behind
  CHECK_THROWS_AS(tms::write_file_atomic(dir / "no" / "such" / "dir.txt", "x"), std::runtime_error);
  { tms::AtomicFile f(dir / "b.txt"); f << "never committed"; }
  CHECK_FALSE(std::filesystem::exists(dir / "b.txt"));
}

TEST_CASE("vtu and pvd: well-formed text with every field") {
  tms::ParticleSet p;
  p.add({0, 0, 0}, 1e-7, {1, 2, 3}, {}, 300, tms::flag::outer);
  p.add({2e-7, 0, 0}, 1e-7, {}, {}, 400, tms::flag::defect);
  tms::VtuFields f;
  f.coordination = {1, 1};
  f.neck_ratio = {0.2, 0.2};
  const std::string v = tms::vtu_text(p, f);
  for (const char* name : {"temperature", "radius", "coordination", "neck_ratio", "outer", "defect", "velocity", "connectivity", "offsets", "types"})
    CHECK(v.find(std::string("Name=\"") + name + "\"") != std::string::npos);
  CHECK(v.find("NumberOfPoints=\"2\" NumberOfCells=\"2\"") != std::string::npos);
  CHECK(v.find("1 2 3\n") != std::string::npos);
  f.neck_ratio = {0.2};
  CHECK_THROWS_AS(tms::vtu_text(p, f), std::invalid_argument);
  const std::string c = tms::pvd_text({{0, "a.vtu"}, {1.5, "b.vtu"}});
  CHECK(c.find("<DataSet timestep=\"1.5\" group=\"\" part=\"0\" file=\"b.vtu\"/>") != std::string::npos);
}

TEST_CASE("checkpoint files: bit-exact round trip, and every bad file is refused") {
  using State = tms::TmsContact<>::State;
  tms::Checkpoint<State> cp;
  cp.particles.add({1.0 / 3.0, 2e-7, -1e-300}, 1.015e-7, {1e-12, 0, 0}, {0, 0, 5}, 1234.5678901234567, tms::flag::outer);
  cp.particles.add({1e-7, 0, 0}, 1.015e-7);
  cp.time = 0.1 * 3;
  cp.steps = 300;
  tms::ContactRecord<State> r{0, 1, 3e-9, true, {}};
  r.state.elastic.plastic_overlap = 1.0 / 7.0;
  r.state.regime = tms::Regime::sintering;
  cp.contacts.push_back(r);
  const auto dir = tms_test_io::temp_dir("checkpoint");
  const auto f = dir / "c.bin";
  tms::write_checkpoint(f, cp, "run A", "blob\0bytes");
  std::string blob;
  const auto back = tms::read_checkpoint<State>(f, "run A", &blob);
  CHECK(blob == "blob");
  CHECK(tms::checkpoint_bytes(back, "run A", "blob") == tms::checkpoint_bytes(cp, "run A", "blob"));
  CHECK(back.particles.temperature[0] == cp.particles.temperature[0]);
  CHECK(back.contacts[0].state.elastic.plastic_overlap == 1.0 / 7.0);
  CHECK(back.time == cp.time);
  CHECK(back.steps == 300);
  CHECK_THROWS_WITH_AS(tms::read_checkpoint<State>(f, "run B"), doctest::Contains("another run"), std::runtime_error);
  std::string bytes = tms::read_file(f);
  bytes[bytes.size() / 2] ^= 1;
  tms::write_file_atomic(f, bytes);
  CHECK_THROWS_WITH_AS(tms::read_checkpoint<State>(f), doctest::Contains("checksum"), std::runtime_error);
  tms::write_file_atomic(f, tms::checkpoint_bytes(cp).substr(0, 40));
  CHECK_THROWS_AS(tms::read_checkpoint<State>(f), std::runtime_error);
  tms::write_file_atomic(f, "hello, world, this is not a checkpoint");
  CHECK_THROWS_WITH_AS(tms::read_checkpoint<State>(f), doctest::Contains("not a tms checkpoint"), std::runtime_error);
  CHECK_THROWS_WITH_AS(tms::read_checkpoint<State>(dir / "none.bin"), doctest::Contains("cannot read"), std::runtime_error);
  using Other = tms::HertzMindlin::State;
  tms::Checkpoint<Other> other;
  other.particles = cp.particles;
  other.contacts.push_back({0, 1, 3e-9, true, {}});
  tms::write_checkpoint(f, other);
  if (sizeof(tms::ContactRecord<Other>) != sizeof(tms::ContactRecord<State>))
    CHECK_THROWS_WITH_AS(tms::read_checkpoint<State>(f), doctest::Contains("another contact law"), std::runtime_error);
}


TEST_CASE("scenario: docs/fast_firing.md's key table is the one the key list makes") {
  const auto doc = std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "docs" / "fast_firing.md";
  std::ifstream in(doc);
  REQUIRE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = tms::scenario_reference_table();
  CHECK_MESSAGE(text.str().find(table) != std::string::npos,
                "docs/fast_firing.md's key table differs from tms::scenario_reference_table(): paste the table printed by it");
}
#endif
