#pragma once
/// \file Writing an output file of the programs (result JSON, SVG pictures, benchmark logs).

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "lgsst/core/error.hpp"

namespace lgsst::io {

/// Writes `text` to `path` through a temporary file (`path` + ".tmp") and a rename, so that a failure
/// never leaves a partial file behind. A path that exists and is neither a regular file nor a folder
/// (/dev/null, /dev/stdout, a FIFO) is written in place: renaming over it would replace the device
/// node with a regular file (as root) or fail. Throws lgsst::Error naming the path.
inline void write_file_atomic(const std::string& path, const std::string& text) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(st)) throw Error("cannot write " + path + ": Is a directory");
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    errno = 0;
    std::ofstream f(path, std::ios::binary);
    if (!f) throw Error("cannot write " + path + ": " + std::strerror(errno != 0 ? errno : EACCES));
    f << text;
    f.flush();
    if (!f) throw Error("cannot write " + path + ": write failed");
    return;
  }
  const std::string tmp = path + ".tmp";
  {
    errno = 0;
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error("cannot write " + path + ": " + std::strerror(errno != 0 ? errno : EACCES));
    f << text;
    f.flush();
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw Error("cannot write " + path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw Error("cannot write " + path + ": " + std::strerror(err));
  }
}

}  // namespace lgsst::io
