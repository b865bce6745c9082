// Checks of tms/benchmark/packed_bed.hpp (run with the tests): the shared packings load with the sizes
// their README states, and malformed files are rejected with the file and line named.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <tms/benchmark/packed_bed.hpp>

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("tms_packed_bed_check_" + name + ".txt");
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& path) {
  try {
    (void)tms::bench::load_packed_bed(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("load_packed_bed reads id x y z r in metres") {
  const std::string path = write_temp("good", "# comment\n1 0.5 -1e-7 2 1.5e-7\n\n2  1 2 3   4e-7\n");
  const tms::ParticleSet p = tms::bench::load_packed_bed(path);
  REQUIRE(p.size() == 2);
  CHECK(p.position[0].x == 0.5);
  CHECK(p.position[0].y == -1e-7);
  CHECK(p.position[1].z == 3.0);
  CHECK(p.radius[1] == 4e-7);
  CHECK(p.temperature.size() == 2);  // complete() filled the defaults
  std::remove(path.c_str());
}

TEST_CASE("load_packed_bed names the file and the line of a malformed entry") {
  const std::string path = write_temp("bad", "1 0 0 0 1e-7\n2 0 0 x 1e-7\n");
  const std::string what = error_of(path);
  CHECK(what.find(path + ":2:") != std::string::npos);
  CHECK(what.find("'x'") != std::string::npos);
  std::remove(path.c_str());

  const std::string short_path = write_temp("short", "1 0 0 0\n");
  CHECK(error_of(short_path).find("too few columns") != std::string::npos);
  std::remove(short_path.c_str());

  const std::string radius_path = write_temp("radius", "1 0 0 0 -1\n");
  CHECK(error_of(radius_path).find("radius must be > 0") != std::string::npos);
  std::remove(radius_path.c_str());

  CHECK(error_of("/nonexistent/packed-bed.txt").find("cannot open '/nonexistent/packed-bed.txt'") !=
        std::string::npos);
}

TEST_CASE("packed_bed(n) reads <folder>/packed-bed-<n/1000>k.txt and checks its size") {
  const auto folder = std::filesystem::temp_directory_path() / "tms_packed_bed_check_folder";
  std::filesystem::create_directories(folder);
  {
    std::ofstream out(folder / "packed-bed-1k.txt");
    for (int i = 0; i < 1000; ++i) out << i << " " << 2e-7 * i << " 0 0 1e-7\n";
  }
  const tms::ParticleSet p = tms::bench::packed_bed(1000, folder.string());
  REQUIRE(p.size() == 1000);
  CHECK(p.position[999].x == doctest::Approx(999 * 2e-7));

  std::ofstream(folder / "packed-bed-2k.txt") << "1 0 0 0 1e-7\n2 1 0 0 1e-7\n";
  CHECK_THROWS_WITH_AS(tms::bench::packed_bed(2000, folder.string()), doctest::Contains("holds 2 particles, not 2000"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(tms::bench::packed_bed(1500, folder.string()), doctest::Contains("whole number of thousands"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(tms::bench::packed_bed(1000, ""), doctest::Contains("TMS_DATA_DIR"), std::invalid_argument);
  std::filesystem::remove_all(folder);
}

TEST_CASE("data_dir: TMS_DATA_DIR at run time, else the folder compiled in") {
  const char* before = std::getenv("TMS_DATA_DIR");
  const std::string saved = before ? before : "";
  ::setenv("TMS_DATA_DIR", "/some/beds", 1);
  CHECK(tms::bench::data_dir() == "/some/beds");
  ::setenv("TMS_DATA_DIR", "", 1);  // empty counts as unset
  CHECK(tms::bench::data_dir() == TMS_SHARED_DATA_DIR);
  if (before) {
    ::setenv("TMS_DATA_DIR", saved.c_str(), 1);
  } else {
    ::unsetenv("TMS_DATA_DIR");
  }
}

TEST_CASE("the shared 20k packed bed matches its README") {
  const std::string path = tms::bench::data_dir() + "/packed-bed-20k.txt";
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: " << path << " not found (set TMS_DATA_DIR)");
    return;
  }
  const tms::ParticleSet p = tms::bench::load_packed_bed(path);
  CHECK(p.size() == 20000);
  CHECK(p.radius.front() == doctest::Approx(1.015e-7));
  double z_max = 0;
  for (const auto& x : p.position) z_max = std::max(z_max, x.z);
  CHECK(z_max < 5.630094e-6);  // inside the cylinder of height 5.630094e-6 m
}
