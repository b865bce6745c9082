// [[walls]] in a scenario (tms/io/scenario_walls.hpp): read with every key, written back by
// scenario_to_toml and reread to the same scenario; every bad wall refused with the file, the wall, the
// key, the value and the allowed range.
#pragma once
#if !defined(__CUDACC__) && __has_include(<toml++/toml.h>)

#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include <tms/io/atomic_file.hpp>
#include <tms/io/scenario.hpp>
#include <tms/io/scenario_toml.hpp>

#include "cases/test_io_scenario.hpp"  // tms_test_io::temp_dir, error_of

namespace tms_test_walls_io {
inline const char* die =
    "[furnace]\nhold_temperature = 1523.15\nhold_time = 10.0\n"
    "[[walls]]\nshape = \"cylinder\"\nplace = \"touching\"\nyoungs_modulus = \"rigid\"\nfriction = 0.3\n"
    "[[walls]]\nshape = \"disc\"\npoint = [0, 0, 3e-6]\nnormal = [0, 0, -1]\nradius = 2e-6\nmotion = \"pressure\"\n"
    "pressure = 30e6\napproach_speed = 1e-8\nyoungs_modulus = \"rigid\"\nfriction = 0.3\n"
    "[[walls]]\nshape = \"plane\"\nthermal = \"isothermal\"\ntemperature = \"hold\"\nconductivity = 7.0\nsinters = true\n";
}  // namespace tms_test_walls_io

TEST_CASE("scenario: [[walls]] are read with every key and survive the resolved TOML") {
  const auto dir = tms_test_io::temp_dir("walls_scenario");
  tms::write_file_atomic(dir / "die.toml", tms_test_walls_io::die);
  const tms::Scenario s = tms::read_scenario(dir / "die.toml");
  REQUIRE(s.walls.size() == 3);
  CHECK(s.walls[0].shape == "cylinder");
  CHECK(s.walls[0].place == "touching");
  CHECK(s.walls[0].youngs_modulus == 0.0);  // "rigid"
  CHECK(s.walls[1].normal[2] == -1.0);
  CHECK(s.walls[1].pressure == 30e6);
  CHECK(s.walls[1].approach_speed == 1e-8);
  CHECK(s.walls[2].thermal == "isothermal");
  CHECK(s.walls[2].temperature == 0.0);  // "hold"
  CHECK(s.walls[2].sinters);
  CHECK(s.walls[2].friction == 0.5);  // the default
  const std::string text = tms::scenario_to_toml(s);
  CHECK(text.find("[[walls]]") != std::string::npos);
  CHECK(text.find("youngs_modulus = 'rigid'") != std::string::npos);
  tms::write_file_atomic(dir / "resolved.toml", text);
  const tms::Scenario again = tms::read_scenario(dir / "resolved.toml");
  CHECK(tms::scenario_to_toml(again) == text);
  CHECK(tms::scenario_to_toml(tms::Scenario{}).find("[[walls]]") == std::string::npos);  // none by default
  // The key table lists every wall key.
  const std::string table = tms::scenario_reference_table();
  tms::ScenarioWall w;
  tms::visit_wall_fields(w, [&](const tms::detail::ScenarioField& f) {
    CHECK(table.find(std::string("`walls.") + f.key + "`") != std::string::npos);
  });
}

TEST_CASE("scenario: a bad wall is refused with the file, the wall, the key, the value and the range") {
  using tms_test_io::error_of;
  const auto f = tms_test_io::temp_dir("walls_bad") / "bad.toml";
  const std::string furnace = "[furnace]\nhold_temperature = 1523.15\nhold_time = 10.0\n";
  std::string e = error_of(f, furnace + "[[walls]]\nshape = \"sphere\"\n");
  CHECK(e.find(f.string()) != std::string::npos);
  CHECK(e.find("[[walls]] 1") != std::string::npos);
  CHECK(e.find("shape = \"sphere\" is not allowed; allowed: one of \"plane\" or \"disc\"") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"plane\"\n[[walls]]\nshape = \"disc\"\nradius = 1e-6\npressure = -5.0\n");
  CHECK(e.find("[[walls]] 2") != std::string::npos);
  CHECK(e.find("pressure = -5.0 is out of range; allowed: [0.0, 1e+10] Pa") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"plane\"\nfricton = 0.2\n");
  CHECK(e.find("unknown key 'fricton' in [[walls]]; did you mean friction?") != std::string::npos);
  e = error_of(f, furnace + "[walls]\nshape = \"plane\"\n");
  CHECK(e.find("walls are [[walls]] tables") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"disc\"\n");
  CHECK(e.find("[[walls]] 1 (disc): radius = 0.0 m must be > 0") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"cylinder\"\nradius = 1e-6\nmotion = \"pressure\"\npressure = 1e6\n");
  CHECK(e.find("needs a flat wall") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"plane\"\nmotion = \"pressure\"\npressure = 1e6\n");
  CHECK(e.find("a pressure-controlled plane needs area > 0") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"disc\"\nradius = 1e-300\nmotion = \"pressure\"\npressure = 1e6\n");
  CHECK(e.find("[[walls]] 1 (disc): a punch's pressure needs an area > 0 m^2, and this disc's own is 0.0 m^2") !=
        std::string::npos);  // before the fix: the library's "motion.area = 0.000000 ... for an infinite plane", exit 1
  e = error_of(f, furnace + "[[walls]]\nshape = \"plane\"\nnormal = [0, 0]\n");
  CHECK(e.find("normal has 2 numbers; allowed: three") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"plane\"\nnormal = [0, 0, 0]\n");
  CHECK(e.find("normal = [0, 0, 0] has no direction") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"plane\"\nthermal = \"isothermal\"\ntemperature = 2000.0\n");
  CHECK(e.find("outside the range of the alumina correlations") != std::string::npos);
  e = error_of(f, furnace + "[[walls]]\nshape = \"plane\"\nfriction = 0.1\n[[walls]]\nshape = \"plane\"\nfriction = 0.2\n"
                            "[[walls]]\nshape = \"plane\"\nfriction = 0.3\n");
  CHECK(e.find("3 different materials") != std::string::npos);
  tms::Scenario s;
  CHECK_THROWS_WITH_AS(tms::apply_override(s, "walls.shape=disc"), doctest::Contains("not with --set"), tms::ScenarioError);
}

TEST_CASE("scenario: a wall key that the wall's shape, motion or thermal condition does not use is refused, not ignored") {
  using tms_test_io::error_of;
  const auto f = tms_test_io::temp_dir("walls_unused") / "unused.toml";
  const std::string furnace = "[furnace]\nhold_temperature = 1523.15\nhold_time = 10.0\n[[walls]]\n";
  // before the fix only the keys of another motion (the 7th and the 8th) were refused; the rest ran, ignored
  const std::pair<const char*, const char*> cases[] = {
      {"shape = \"plane\"\nradius = 1e-6\n", "[[walls]] 1 (plane): radius = 1e-06 is a disc's or a cylinder's key; this wall is a plane"},
      {"shape = \"disc\"\nradius = 1e-6\nwidth = 1e-6\n", "width = 1e-06 is a rectangle's key; this wall is a disc"},
      {"shape = \"plane\"\nlength = 1e-6\n", "length = 1e-06 is a rectangle's or a cylinder's key"},
      {"shape = \"disc\"\nradius = 1e-6\naxis = [0, 1, 0]\n", "axis = [0.0, 1.0, 0.0] is a rectangle's key"},
      {"shape = \"plane\"\nside = \"outside\"\n", "side = \"outside\" is a cylinder's key"},
      {"shape = \"plane\"\napproach_speed = 1e-8\n", "approach_speed = 1e-08 is a punch's (motion = \"pressure\") key; this wall is a plane "
                                                       "with motion = \"fixed\""},
      {"shape = \"plane\"\nmotion = \"velocity\"\nvelocity = [0, 0, 1e-9]\npressure = 1e6\n",
       "pressure = 1e+06 is a punch's (motion = \"pressure\") key; this wall is a plane with motion = \"velocity\""},
      {"shape = \"disc\"\nradius = 1e-6\nmotion = \"pressure\"\npressure = 1e6\nvelocity = [0, 0, 1e-9]\n",
       "velocity = [0.0, 0.0, 1e-09] is motion = \"velocity\"'s key"},
      {"shape = \"plane\"\nconductivity = 7.0\n", "conductivity = 7.0 is an isothermal wall's (thermal = \"isothermal\") key; this wall is "
                                                 "a plane with motion = \"fixed\" and thermal = \"adiabatic\" (leave the key out)"},
      {"shape = \"plane\"\ntemperature = 1500.0\n", "temperature = 1500.0 is an isothermal wall's"},
  };
  for (const auto& [wall, message] : cases) {
    const std::string e = error_of(f, furnace + wall);
    INFO(wall, ": ", e);
    CHECK(e.find(f.string()) != std::string::npos);
    CHECK(e.find(message) != std::string::npos);
  }
  // a key at its default is not "given": the resolved TOML of every wall lists them all and rereads
  const auto dir = tms_test_io::temp_dir("walls_unused_defaults");
  tms::write_file_atomic(dir / "die.toml", tms_test_walls_io::die);
  tms::write_file_atomic(dir / "resolved.toml", tms::scenario_to_toml(tms::read_scenario(dir / "die.toml")));
  CHECK(tms::read_scenario(dir / "resolved.toml").walls.size() == 3);
}

#endif
