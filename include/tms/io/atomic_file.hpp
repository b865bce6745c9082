// tms/io/atomic_file.hpp: every output file is written to a temporary file beside it and renamed over
// the target when complete, so a reader (or a crash, or Ctrl-C) never sees a half-written file. Host
// only. rename(2) within one directory is atomic on POSIX file systems.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

namespace tms {

// Writes `content` to `path` atomically (temporary "<path>.tmp.<pid>" + rename). Throws
// std::runtime_error naming the file on any failure; the target is then unchanged.
inline void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string() + " (does the folder exist and is it writable?)");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("writing " + path.string() + " failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

// A text file built in memory and committed atomically: AtomicFile f(path); f << ...; f.commit();
// Destroyed without commit(), it writes nothing.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path) : path_(std::move(path)) {}
  template <class T>
  AtomicFile& operator<<(const T& v) {
    buffer_ << v;
    return *this;
  }
  std::ostringstream& stream() { return buffer_; }
  void commit() { write_file_atomic(path_, buffer_.str()); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ostringstream buffer_;
};

// Reads a whole file; throws std::runtime_error naming it if it cannot be read.
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string() + " (missing file?)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace tms
