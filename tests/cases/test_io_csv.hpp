// Particle CSV files: an exact round trip, atomic writes, and malformed input reported with the file
// name and the line number. The background writer of the output files: order and errors.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/io/background_writer.hpp"
#include "tms/io/particle_csv.hpp"

namespace tms_test_csv {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool same_bits(const tms::Vec3& a, const tms::Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

// The line number of a FormatError thrown by parsing `text`, or 0 if none was thrown.
inline std::size_t error_line(const std::string& text, std::string* message = nullptr) {
  try {
    (void)tms::io::parse_particle_csv(text, "bed.csv");
  } catch (const tms::io::FormatError& e) {
    if (message) *message = e.what();
    CHECK(e.file() == "bed.csv");
    return e.line();
  }
  return 0;
}

inline std::filesystem::path scratch_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "tms_test_io_csv";
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace tms_test_csv

TEST_CASE("particle CSV: write then read gives back every bit") {
  std::uint64_t s = 12345;
  const auto next = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  tms::ParticleSet p;
  for (int i = 0; i < 500; ++i) {
    const double scale = std::pow(10.0, -12 + 10 * next());  // 1e-12 .. 1e-2 m: all digits matter
    p.add({scale * (next() - 0.5), scale * (next() - 0.5), scale * next()}, scale * (0.1 + next()),
          {next() - 0.5, -next(), 1e-300 * next()}, {1e5 * next(), 0, -0.0}, 298.15 + 1500 * next(),
          static_cast<unsigned>(i % 8), i % 3);
  }
  p.add({0.1, 0.2, 0.3}, std::numeric_limits<double>::denorm_min());  // the smallest positive double
  p.add({std::numeric_limits<double>::max(), -1e308, 5e-324}, std::numeric_limits<double>::max());

  const auto path = tms_test_csv::scratch_dir() / "roundtrip.csv";
  tms::io::write_particle_csv(path, p);
  const tms::ParticleSet q = tms::io::read_particle_csv(path);
  REQUIRE(q.size() == p.size());
  bool exact = true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    exact = exact && tms_test_csv::same_bits(p.position[i], q.position[i]) &&
            tms_test_csv::same_bits(p.radius[i], q.radius[i]) &&
            tms_test_csv::same_bits(p.velocity[i], q.velocity[i]) &&
            tms_test_csv::same_bits(p.angular_velocity[i], q.angular_velocity[i]) &&
            tms_test_csv::same_bits(p.temperature[i], q.temperature[i]) && p.flags[i] == q.flags[i] &&
            p.material[i] == q.material[i];
  }
  CHECK(exact);

  // atomic: overwriting leaves one complete file and no temporary beside it
  tms::io::write_particle_csv(path, q);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path()))
    files += e.path().filename().string().rfind("roundtrip.csv", 0) == 0;
  CHECK(files == 1);
  CHECK(tms::io::read_particle_csv(path).size() == p.size());
  std::filesystem::remove(path);
}

TEST_CASE("particle CSV: columns in any order, optional ones defaulted, comments and blank lines skipped") {
  const std::string text =
      "# a packing from elsewhere\n"
      "radius, z ,y,x,temperature\r\n"
      "\n"
      "1e-7,0,0,0,300\n"
      "  2e-7 , 1 , 2 , 3 , 1500.5 \n";
  const tms::ParticleSet p = tms::io::parse_particle_csv(text);
  REQUIRE(p.size() == 2);
  CHECK(p.position[1] == tms::Vec3{3, 2, 1});
  CHECK(p.radius[1] == 2e-7);
  CHECK(p.temperature[1] == 1500.5);
  CHECK(p.velocity[1] == tms::Vec3{});
  CHECK(p.flags[1] == 0u);
  CHECK(p.material[0] == 0);
  CHECK(tms::io::parse_particle_csv("x,y,z,radius\n0,0,0,1\n", "f", 1000.0).temperature[0] == 1000.0);
}

TEST_CASE("particle CSV: malformed input names the file and the line") {
  using tms_test_csv::error_line;
  const std::string head = "x,y,z,radius,flags\n";
  std::string msg;
  CHECK(error_line(head + "0,0,0,1,0\n0,0,1,1\n", &msg) == 3);  // too few fields
  CHECK(msg.find("bed.csv:3:") == 0);
  CHECK(msg.find("expected 5 fields, found 4") != std::string::npos);
  CHECK(error_line(head + "0,0,0,1,0\n\n# note\n0,0,abc,1,0\n", &msg) == 5);  // not a number
  CHECK(msg.find("'abc'") != std::string::npos);
  CHECK(error_line(head + "0,0,nan,1,0\n") == 2);               // NaN
  CHECK(error_line(head + "0,0,inf,1,0\n") == 2);               // infinity
  CHECK(error_line(head + "0,0,0,-1,0\n", &msg) == 2);          // negative radius
  CHECK(msg.find("radius must be > 0") != std::string::npos);
  CHECK(error_line(head + "0,0,0,0,0\n") == 2);                 // zero radius
  CHECK(error_line(head + "0,0,0,1,-3\n") == 2);                // flags not unsigned
  CHECK(error_line(head + "0,0,0,1,2.5\n") == 2);               // flags not an integer
  CHECK(error_line(head + "0,0,0,1,0,\n") == 2);                // trailing field
  CHECK(error_line(head + "0,0,1e999,1,0\n") == 2);             // out of range
  CHECK(error_line(head + "1,2,3,1,0\n0,0,0,1,0\n1,2,3,2,0\n", &msg) == 4);  // duplicate position
  CHECK(msg.find("line 2") != std::string::npos);
  CHECK(error_line("x,y,z\n0,0,0\n", &msg) == 1);               // missing required column
  CHECK(msg.find("'radius'") != std::string::npos);
  CHECK(error_line("x,y,z,radius,colour\n", &msg) == 1);        // unknown column
  CHECK(msg.find("'colour'") != std::string::npos);
  CHECK(error_line("x,y,z,radius,x\n") == 1);                   // repeated column
  CHECK(error_line("x,y,z,radius,temperature\n0,0,0,1,-5\n") == 2);  // temperature <= 0 K
  CHECK(error_line("x,y,z,radius,material\n0,0,0,1,-1\n") == 2);     // material < 0
  CHECK_THROWS_AS(tms::io::parse_particle_csv("# only a comment\n"), tms::io::FormatError);
  CHECK(tms::io::parse_particle_csv("x,y,z,radius\n").size() == 0);  // a header alone: no particles
  CHECK_THROWS_AS(tms::io::read_particle_csv(tms_test_csv::scratch_dir() / "does-not-exist.csv"), std::runtime_error);

  // writing refuses what reading would refuse
  tms::ParticleSet bad;
  bad.add({0, 0, std::nan("")}, 1.0);
  CHECK_THROWS_AS((void)tms::io::format_particle_csv(bad), std::invalid_argument);
}

TEST_CASE("BackgroundWriter: jobs run in order; a failed job's error reaches the caller and drops what follows") {
  std::vector<int> done;  // touched by the worker only until drain() returns
  tms::BackgroundWriter w;
  for (int k = 0; k < 200; ++k) w.submit([&done, k] { done.push_back(k); });
  w.drain();
  REQUIRE(done.size() == 200);
  for (int k = 0; k < 200; ++k) CHECK(done[k] == k);
  CHECK(w.pending() == 0);

  bool after = false;
  std::promise<void> gate;  // holds the worker so that both jobs below are queued before the failure
  std::shared_future<void> open = gate.get_future().share();
  w.submit([open] { open.wait(); });
  w.submit([] { throw std::runtime_error("disk full"); });
  w.submit([&after] { after = true; });  // queued behind the failure: dropped, its file left alone
  gate.set_value();
  CHECK_THROWS_WITH_AS(w.drain(), "disk full", std::runtime_error);
  CHECK_FALSE(after);
  // the error is reported once; the writer takes new jobs afterwards
  w.submit([&after] { after = true; });
  w.drain();
  CHECK(after);
}
