#pragma once
/// \file Reading an input file (problem, map, image, signal) and writing an output file (result JSON,
/// SVG pictures, benchmark logs) of the programs: one reader and one writer, so that every program and
/// the Python module say the same thing about the same bad file name.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"

namespace lgsst::io {

/// A whole file's bytes, or why they could not be read.
struct FileText {
  std::string text;
  std::string error;  ///< empty when read; else the reason ("No such file or directory", ...)
};

/// Reads the whole file at `path`. Never throws for a bad path: the caller puts `error` in its own
/// message (a problem's `/`, a map's `/workspace/map`, a program's prefix).
inline FileText read_file(const std::string& path) {
  // A NUL would end the name the system opens there ("a\0b.json" opens "a").
  if (path.find('\0') != std::string::npos) return {{}, "a file name cannot hold a NUL character"};
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return {{}, std::strerror(EISDIR)};
  errno = 0;
  std::ifstream f(path, std::ios::binary);
  if (!f) return {{}, std::strerror(errno != 0 ? errno : ENOENT)};
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) return {{}, std::strerror(errno != 0 ? errno : EIO)};
  return {std::move(ss).str(), {}};
}

/// Writes `text` to `path` through a temporary file (`path` + ".tmp") and a rename, so that a failure
/// never leaves a partial file behind. A path that exists and is neither a regular file nor a folder
/// (/dev/null, /dev/stdout, a FIFO) is written in place: renaming over it would replace the device
/// node with a regular file (as root) or fail. Throws lgsst::Error naming the path (control
/// characters escaped, see printable()).
inline void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string named = "cannot write " + printable(path) + ": ";
  // A NUL would end the name the system opens there: "a\0b.json" would write "a".
  if (path.find('\0') != std::string::npos) throw Error(named + "a file name cannot hold a NUL character");
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(st)) throw Error(named + std::strerror(EISDIR));
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    errno = 0;
    std::ofstream f(path, std::ios::binary);
    if (!f) throw Error(named + std::strerror(errno != 0 ? errno : EACCES));
    f << text;
    f.flush();
    if (!f) throw Error(named + "write failed");
    return;
  }
  const std::string tmp = path + ".tmp";
  {
    errno = 0;
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(named + std::strerror(errno != 0 ? errno : EACCES));
    f << text;
    f.flush();
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw Error(named + "write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw Error(named + std::strerror(err));
  }
}

}  // namespace lgsst::io
