// tms/benchmark/packed_bed.hpp: the shared benchmark packings (packed-bed-20k.txt, packed-bed-100k.txt:
// jammed spheres in a cylinder, see the README beside them) read into a tms::ParticleSet, so that
// every benchmark, tms's own and a user's, times the same particles. Host only; needs nothing but
// tms::tms (the timed loops are tms/benchmark/timing.hpp, which needs Google Benchmark).
//
//   const tms::ParticleSet bed = tms::bench::packed_bed(20000);       // from tms::bench::data_dir()
//   const tms::ParticleSet own = tms::bench::load_packed_bed("my-bed.txt");
//
// Where the beds are: the environment variable TMS_DATA_DIR at run time, else the folder the program
// was compiled with (-DTMS_SHARED_DATA_DIR="..."; tms's own benchmarks get the CMake cache variable of
// that name). Errors name the file, and the line of a malformed entry.
#pragma once

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms::bench {

// The folder holding packed-bed-*.txt: the environment variable TMS_DATA_DIR if set and not empty,
// else TMS_SHARED_DATA_DIR if the program was compiled with it, else "" (none known).
inline std::string data_dir() {
  if (const char* env = std::getenv("TMS_DATA_DIR"); env != nullptr && *env != '\0') return env;
#ifdef TMS_SHARED_DATA_DIR
  return TMS_SHARED_DATA_DIR;
#else
  return {};
#endif
}

namespace detail {

inline std::string_view next_token(std::string_view& rest) {
  std::size_t b = 0;
  while (b < rest.size() && std::isspace(static_cast<unsigned char>(rest[b]))) ++b;
  std::size_t e = b;
  while (e < rest.size() && !std::isspace(static_cast<unsigned char>(rest[e]))) ++e;
  const std::string_view token = rest.substr(b, e - b);
  rest.remove_prefix(e);
  return token;
}

inline bool parse_number(std::string_view token, double& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc{} && ptr == end && std::isfinite(value);
}

}  // namespace detail

// One particle a line, `id x y z r`, whitespace-separated, SI units (metres). Blank lines and lines
// starting with '#' are skipped. Velocities, temperatures etc. take ParticleSet::complete()'s defaults.
// Throws std::runtime_error naming the file (and the line) when the file is missing or malformed.
inline tms::ParticleSet load_packed_bed(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("load_packed_bed: cannot open '" + path +
                             "' (set TMS_DATA_DIR to the folder with packed-bed-*.txt)");
  }
  tms::ParticleSet particles;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::string_view rest = line;
    const std::string_view first = detail::next_token(rest);
    if (first.empty() || first.front() == '#') continue;
    const auto fail = [&](const std::string& why) {
      return std::runtime_error("load_packed_bed: " + path + ":" + std::to_string(line_number) + ": " +
                                why + " (expected 'id x y z r', SI units), got '" + line + "'");
    };
    double values[4];
    for (double& v : values) {
      const std::string_view token = detail::next_token(rest);
      if (token.empty()) throw fail("too few columns");
      if (!detail::parse_number(token, v)) throw fail("'" + std::string(token) + "' is not a finite number");
    }
    if (!detail::next_token(rest).empty()) throw fail("too many columns");
    if (!(values[3] > 0.0)) throw fail("radius must be > 0");
    particles.position.push_back(tms::Vec3{values[0], values[1], values[2]});
    particles.radius.push_back(values[3]);
  }
  if (in.bad()) throw std::runtime_error("load_packed_bed: read error in '" + path + "'");
  if (particles.size() == 0) throw std::runtime_error("load_packed_bed: '" + path + "' holds no particles");
  particles.complete();
  return particles;
}

// The shared bed of n particles, <folder>/packed-bed-<n/1000>k.txt (n = 20000 or 100000 in the shared
// data). Throws std::invalid_argument when no folder is known or n is not a whole number of thousands,
// std::runtime_error when the file is missing, malformed or holds another number of particles.
inline tms::ParticleSet packed_bed(std::size_t n, const std::string& folder = data_dir()) {
  if (n == 0 || n % 1000 != 0) {
    throw std::invalid_argument("packed_bed: n = " + std::to_string(n) +
                                ": the shared beds hold a whole number of thousands of particles (20000, 100000)");
  }
  const std::string name = "packed-bed-" + std::to_string(n / 1000) + "k.txt";
  if (folder.empty()) {
    throw std::invalid_argument("packed_bed: no folder for " + name +
                                ": set the environment variable TMS_DATA_DIR to the folder that holds it, or "
                                "compile with -DTMS_SHARED_DATA_DIR=\"<folder>\"");
  }
  const std::string path = folder + "/" + name;
  tms::ParticleSet bed = load_packed_bed(path);
  if (bed.size() != n) {
    throw std::runtime_error("packed_bed: '" + path + "' holds " + std::to_string(bed.size()) + " particles, not " +
                             std::to_string(n));
  }
  return bed;
}

}  // namespace tms::bench
