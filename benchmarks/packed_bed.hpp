// benchmarks/packed_bed.hpp: reads the benchmark packings (/work/shared/data/packed-bed-*.txt, see
// the README beside them) into a tms::ParticleSet. Host only; errors name the file and the line.
#pragma once

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "tms/core/particles.hpp"

#ifndef TMS_SHARED_DATA_DIR
#define TMS_SHARED_DATA_DIR "../shared/data"  // the benchmarks' CMake passes the configured folder
#endif

namespace tms::bench {

// The folder holding packed-bed-*.txt: environment variable TMS_DATA_DIR if set and not empty,
// else the folder configured at build time (CMake cache variable TMS_SHARED_DATA_DIR).
inline std::string data_dir() {
  if (const char* env = std::getenv("TMS_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return TMS_SHARED_DATA_DIR;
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

}  // namespace tms::bench
