// tms/io/atomic_file.hpp: every output file is written to a temporary file beside it and renamed over
// the target when complete, so a reader (or a crash, or Ctrl-C) never sees a half-written file. Host
// only. rename(2) within one directory is atomic on POSIX file systems. A process killed mid-write
// leaves its temporary; remove_stale_temporaries() removes those whose process has ended.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

namespace tms {

// The name write_file_atomic gives the temporary of `target_name` in this process.
inline std::string temporary_name(const std::string& target_name) { return target_name + ".tmp." + std::to_string(::getpid()); }

// Writes `content` to `path` atomically (temporary "<path>.tmp.<pid>" + rename). Throws
// std::runtime_error naming the file on any failure; the target is then unchanged.
inline void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path tmp = temporary_name(path.string());
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int e = errno;
      throw std::runtime_error("cannot write " + tmp.string() + (e ? std::string(": ") + std::strerror(e) : std::string()) +
                               " (does the folder exist and is it writable?)");
    }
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
    const std::string why = ec.message();  // before remove() reuses ec
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + why);
  }
}

// Splits "<target>.tmp.<pid>" (a temporary of write_file_atomic) into target and pid; false for any
// other name.
inline bool parse_temporary_name(const std::string& name, std::string& target, long& pid) {
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0 || at + 5 == name.size()) return false;
  const std::string digits = name.substr(at + 5);
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  target = name.substr(0, at);
  pid = std::stol(digits);
  return pid > 0;
}

// Whether process `pid` has ended (a temporary it left can go); a process of another user is alive.
inline bool process_has_ended(long pid) {
  if (pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// Removes the temporaries that write_file_atomic left in `dir` when its process was killed mid-write:
// only names "<target>.tmp.<pid>" with is_ours(target) true and a pid that has ended (a live process
// may still be writing). Returns the removed paths.
template <class IsOurs>
std::vector<std::filesystem::path> remove_stale_temporaries(const std::filesystem::path& dir, IsOurs&& is_ours) {
  std::vector<std::filesystem::path> removed;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::string target;
    long pid = 0;
    if (!it->is_regular_file(ec) || !parse_temporary_name(it->path().filename().string(), target, pid)) continue;
    if (!is_ours(target) || !process_has_ended(pid)) continue;
    std::error_code rm;
    if (std::filesystem::remove(it->path(), rm)) removed.push_back(it->path());
  }
  return removed;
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
