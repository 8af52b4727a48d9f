#pragma once
/// \file Reading a ROS map_server map (FORMATS.md section 3, `workspace.map`): the flat YAML file (`image`,
/// `resolution`, `origin`, `negate`, `occupied_thresh`, `free_thresh`, optional `mode`) and its image, a PGM
/// (binary P5 or ASCII P2, maxval 255) or an 8-bit grayscale PNG (through Debian's stb_image when
/// <stb/stb_image.h> is installed; without it a PNG map is a clear error). A cell is free iff its occupancy,
/// (255 - v) / 255 (v / 255 when negate is 1), is below free_thresh; the image's bottom row is at `origin`.
///
/// Strict readings where FORMATS.md is silent, the same as the independent checker's (validate.py
/// load_map): every key but `mode` is required, no other key is allowed, `mode` is trinary or scale (which
/// classify cells alike; raw is refused), `origin` is [x, y, 0] (a rotated grid is refused), negate is 0 or
/// 1, both thresholds lie in [0, 1] with free_thresh <= occupied_thresh; `image` is relative to the YAML
/// file's folder. Every error is an lgsst::Error whose message names the file and the key or byte at fault.

#include <lgsst/core/error.hpp>
#include <lgsst/core/format.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/io/file.hpp>
#include <lgsst/world/occupancy_grid.hpp>

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#if defined(__has_include)
#if __has_include(<stb/stb_image.h>)
#define LGSST_HAVE_STB_IMAGE 1
#endif
#endif

#ifdef LGSST_HAVE_STB_IMAGE
// Every translation unit gets its own static copy of the PNG decoder (the library is header-only).
#ifndef STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#endif
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#define STBI_FAILURE_USERMSG
#include <stb/stb_image.h>
#endif

namespace lgsst::io {

/// The fields of a map_server YAML file.
struct MapMeta {
  std::string image;
  double resolution = 0;
  Vec2 origin = Vec2::Zero();
  int negate = 0;
  double occupied_thresh = 0;
  double free_thresh = 0;
  std::string mode = "trinary";
};

/// Largest image accepted (cells): a 16384 x 16384 map; beyond it the grid and its distance transform
/// would take gigabytes.
inline constexpr std::size_t kMaxMapCells = std::size_t{16384} * 16384;

namespace detail {

inline std::string read_bytes(const std::string& path, const std::string& what) {
  FileText f = read_file(path);
  if (!f.error.empty()) throw Error("cannot read " + what + " " + printable(path) + ": " + f.error);
  return std::move(f.text);
}

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

inline double map_number(const std::string& text, const std::string& key) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = t.empty() ? 0.0 : std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size()) throw Error(key + ": expected a number, found \"" + t + "\"");
  if (!std::isfinite(v) || errno == ERANGE)
    throw Error(key + ": expected a finite number, found \"" + t + "\"");
  return v;
}

}  // namespace detail

/// Parses the flat `key: value` lines of a map_server YAML file (comments from `#` at a line start or after a
/// blank; values may be quoted). Throws lgsst::Error naming the line or the key.
inline MapMeta parse_map_yaml(const std::string& text) {
  static const char* const keys[] = {"image",           "resolution",  "origin", "negate",
                                     "occupied_thresh", "free_thresh", "mode"};
  std::map<std::string, std::string> raw;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    // YAML allows no control character but tab (and the line ends); refused here, none reaches a
    // message below, which quotes the line's text (a NUL would end it).
    if (const char* c = first_control_character(line, "\t\r"))
      throw Error("line " + std::to_string(n) + ": control character " + printable(std::string_view(c, 1)) +
                  " (a YAML file holds none but tab)");
    for (std::size_t i = 0; i < line.size(); ++i)
      if (line[i] == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
        line.resize(i);
        break;
      }
    if (detail::trim(line).empty()) continue;
    const auto colon = line.find(':');
    const std::string where = "line " + std::to_string(n) + ": ";
    if (colon == std::string::npos || line[0] == ' ' || line[0] == '\t' || line[0] == '-' ||
        detail::trim(line.substr(0, colon)).empty())
      throw Error(where + "expected a flat `key: value` line, found \"" + detail::trim(line) + "\"");
    const std::string key = detail::trim(line.substr(0, colon));
    std::string value = detail::trim(line.substr(colon + 1));
    bool known = false;
    for (const char* k : keys) known = known || key == k;
    if (!known)
      throw Error(where + "unknown key \"" + key +
                  "\" (known: image, resolution, origin, negate, occupied_thresh, free_thresh, mode)");
    if (raw.count(key) != 0) throw Error(where + "key \"" + key + "\" given twice");
    if (value.size() >= 2 && value.front() == value.back() && (value.front() == '"' || value.front() == '\''))
      value = value.substr(1, value.size() - 2);
    raw[key] = value;
  }
  for (const char* k : keys)
    if (std::string(k) != "mode" && raw.count(k) == 0) throw Error(std::string("missing key \"") + k + "\"");
  MapMeta m;
  m.image = raw["image"];
  if (m.image.empty()) throw Error("image: empty");
  m.resolution = detail::map_number(raw["resolution"], "resolution");
  if (!(m.resolution > 0)) throw Error("resolution: expected a number > 0, found " + raw["resolution"]);
  const std::string o = raw["origin"];
  if (o.size() < 2 || o.front() != '[' || o.back() != ']')
    throw Error("origin: expected [x, y, yaw], found \"" + o + "\"");
  std::vector<std::string> parts;
  std::stringstream ss(o.substr(1, o.size() - 2));
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (!o.empty() && o[o.size() - 2] == ',') parts.emplace_back();  // a trailing comma is an empty element
  if (parts.size() != 3) throw Error("origin: expected three numbers [x, y, yaw], found \"" + o + "\"");
  const double ox = detail::map_number(parts[0], "origin");
  const double oy = detail::map_number(parts[1], "origin");
  const double yaw = detail::map_number(parts[2], "origin");
  if (yaw != 0.0)
    throw Error("origin: yaw " + detail::trim(parts[2]) + " is not supported (the grid is unrotated: yaw 0)");
  m.origin = Vec2(ox, oy);
  if (raw["negate"] != "0" && raw["negate"] != "1")
    throw Error("negate: expected 0 or 1, found \"" + raw["negate"] + "\"");
  m.negate = raw["negate"] == "1" ? 1 : 0;
  m.occupied_thresh = detail::map_number(raw["occupied_thresh"], "occupied_thresh");
  m.free_thresh = detail::map_number(raw["free_thresh"], "free_thresh");
  for (const auto* k : {"occupied_thresh", "free_thresh"}) {
    const double v = std::string(k) == "free_thresh" ? m.free_thresh : m.occupied_thresh;
    if (!(v >= 0.0 && v <= 1.0))
      throw Error(std::string(k) + ": expected a number in [0, 1], found " + raw[k]);
  }
  if (m.free_thresh > m.occupied_thresh)
    throw Error("free_thresh " + raw["free_thresh"] + " above occupied_thresh " + raw["occupied_thresh"]);
  if (raw.count("mode") != 0) m.mode = raw["mode"];
  if (m.mode != "trinary" && m.mode != "scale")
    throw Error("mode: \"" + m.mode + "\" not supported (supported: trinary, scale)");
  return m;
}

/// An 8-bit grayscale image, rows top to bottom.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

namespace detail {

inline void check_size(long long w, long long h, const char* kind) {
  if (w < 1 || h < 1)
    throw Error(std::string(kind) + " image size " + std::to_string(w) + " x " + std::to_string(h));
  if (w > 1000000 || h > 1000000 || static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > kMaxMapCells)
    throw Error(std::string(kind) + " image size " + std::to_string(w) + " x " + std::to_string(h) +
                " is too large (at most " + std::to_string(kMaxMapCells) + " cells)");
}

}  // namespace detail

/// Binary (P5) or ASCII (P2) PGM with maxval 255 (`#` comments in the header).
inline GrayImage read_pgm(const std::string& data) {
  const bool ascii = data.size() >= 2 && data[0] == 'P' && data[1] == '2';
  const bool binary = data.size() >= 2 && data[0] == 'P' && data[1] == '5';
  auto space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  if ((!ascii && !binary) || data.size() < 3 || !space(data[2]))
    throw Error("not a PGM image: the file does not start with P5 or P2");
  std::size_t pos = 2;
  auto skip = [&] {
    while (pos < data.size() && (space(data[pos]) || data[pos] == '#')) {
      if (data[pos] == '#')
        while (pos < data.size() && data[pos] != '\n' && data[pos] != '\r') ++pos;
      else
        ++pos;
    }
  };
  auto field = [&](const char* what) {
    skip();
    const std::size_t start = pos;
    long long v = 0;
    while (pos < data.size() && data[pos] >= '0' && data[pos] <= '9' && pos - start < 12)
      v = v * 10 + (data[pos++] - '0');
    if (pos == start) throw Error(std::string("bad PGM header: expected the ") + what);
    if (pos < data.size() && data[pos] >= '0' && data[pos] <= '9')
      throw Error(std::string("bad PGM header: the ") + what + " is too large");
    return v;
  };
  const long long w = field("width");
  const long long h = field("height");
  const long long maxval = field("maxval");
  detail::check_size(w, h, "PGM");
  if (maxval != 255)
    throw Error("PGM maxval " + std::to_string(maxval) + " is not supported: expected 255 (8-bit)");
  GrayImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (binary) {
    if (pos >= data.size() || !space(data[pos]))
      throw Error("bad PGM header: expected one whitespace character after maxval");
    ++pos;
    if (data.size() - pos != n)
      throw Error("PGM holds " + std::to_string(data.size() - pos) + " bytes of pixels, expected " +
                  std::to_string(w) + " x " + std::to_string(h) + " = " + std::to_string(n));
    img.pixels.assign(data.begin() + static_cast<std::ptrdiff_t>(pos), data.end());
    return img;
  }
  if (data.size() - pos < 2 * n - 1)  // each value takes a digit and a separator: truncated before reading
    throw Error("PGM (P2) holds too few pixel values for " + std::to_string(w) + " x " + std::to_string(h));
  img.pixels.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    skip();
    if (pos >= data.size())
      throw Error("PGM (P2) holds " + std::to_string(i) + " pixel values, expected " + std::to_string(n));
    const long long v = field("pixel value");
    if (v > 255)
      throw Error("PGM (P2) pixel " + std::to_string(i) + " is " + std::to_string(v) + ", above maxval 255");
    img.pixels[i] = static_cast<std::uint8_t>(v);
  }
  skip();
  if (pos != data.size()) throw Error("PGM (P2) holds more than " + std::to_string(n) + " pixel values");
  return img;
}

/// True when PNG maps can be read (stb_image was found at build time).
inline constexpr bool kPngSupported =
#ifdef LGSST_HAVE_STB_IMAGE
    true;
#else
    false;
#endif

/// 8-bit grayscale PNG (colour type 0, bit depth 8), decoded by stb_image.
inline GrayImage read_png(const std::string& data) {
  if (data.size() < 33 || data.compare(12, 4, "IHDR") != 0) throw Error("PNG truncated: no IHDR chunk");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned long long>(static_cast<unsigned char>(data[at])) << 24) |
           (static_cast<unsigned long long>(static_cast<unsigned char>(data[at + 1])) << 16) |
           (static_cast<unsigned long long>(static_cast<unsigned char>(data[at + 2])) << 8) |
           static_cast<unsigned long long>(static_cast<unsigned char>(data[at + 3]));
  };
  const auto w = static_cast<long long>(be32(16));
  const auto h = static_cast<long long>(be32(20));
  const int depth = static_cast<unsigned char>(data[24]);
  const int colour = static_cast<unsigned char>(data[25]);
  if (colour != 0 || depth != 8)
    throw Error("PNG colour type " + std::to_string(colour) + ", bit depth " + std::to_string(depth) +
                " is not supported: expected 8-bit grayscale (colour type 0, bit depth 8)");
  detail::check_size(w, h, "PNG");
#ifdef LGSST_HAVE_STB_IMAGE
  if (data.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("PNG file too large");
  int x = 0, y = 0, channels = 0;
  stbi_uc* px = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(data.data()),
                                      static_cast<int>(data.size()), &x, &y, &channels, 1);
  if (px == nullptr) throw Error(std::string("PNG cannot be decoded: ") + stbi_failure_reason());
  GrayImage img;
  img.width = x;
  img.height = y;
  img.pixels.assign(px, px + static_cast<std::size_t>(x) * static_cast<std::size_t>(y));
  stbi_image_free(px);
  if (x != w || y != h) throw Error("PNG decoded to a different size than its header says");
  return img;
#else
  throw Error(
      "PNG maps need stb_image (Debian package libstb-dev), which was not found when lgsst was built; "
      "convert the image to PGM");
#endif
}

/// A map read from its YAML file: the fields, the image and the occupancy grid.
struct LoadedMap {
  std::string path;        ///< the YAML file
  std::string image_path;  ///< the image file (relative to the YAML file's folder)
  MapMeta meta;
  world::OccupancyGrid grid;
};

/// Reads the map_server YAML file at `path` and its image; throws lgsst::Error naming the file and fault.
inline LoadedMap load_map(const std::string& path) {
  const std::string text = detail::read_bytes(path, "map file");
  MapMeta meta;
  try {
    meta = parse_map_yaml(text);
  } catch (const Error& e) {
    throw Error("map file " + printable(path) + ": " + e.what());
  }
  const std::filesystem::path img_rel(meta.image);
  const std::string image_path =
      img_rel.is_absolute() ? meta.image : (std::filesystem::path(path).parent_path() / img_rel).string();
  std::string data;
  try {
    data = detail::read_bytes(image_path, "image");
  } catch (const Error& e) {
    throw Error("map file " + printable(path) + ": " + e.what());
  }
  GrayImage img;
  try {
    if (data.size() >= 8 && data.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0)
      img = read_png(data);
    else if (!data.empty() && data[0] == 'P')
      img = read_pgm(data);
    else
      throw Error("not a PGM (P5, P2) or PNG image");
  } catch (const Error& e) {
    throw Error("map image " + printable(image_path) + ": " + e.what());
  }
  // Occupancy of every pixel value, then rows flipped so that row 0 is the bottom one (at the origin).
  std::uint8_t table[256];
  for (int v = 0; v < 256; ++v) {
    const double occ = meta.negate == 1 ? v / 255.0 : (255 - v) / 255.0;
    table[v] = occ < meta.free_thresh ? 0 : 1;
  }
  const auto w = static_cast<std::size_t>(img.width);
  const auto h = static_cast<std::size_t>(img.height);
  std::vector<std::uint8_t> blocked(w * h);
  for (std::size_t r = 0; r < h; ++r)
    for (std::size_t c = 0; c < w; ++c) blocked[(h - 1 - r) * w + c] = table[img.pixels[r * w + c]];
  const Vec2 hi(meta.origin.x() + static_cast<double>(w) * meta.resolution,
                meta.origin.y() + static_cast<double>(h) * meta.resolution);
  if (!std::isfinite(hi.x()) || !std::isfinite(hi.y()))
    throw Error("map file " + printable(path) + ": resolution " + std::to_string(meta.resolution) +
                " times the image size overflows");
  world::OccupancyGrid grid(img.width, img.height, meta.resolution, meta.origin, std::move(blocked));
  return LoadedMap{path, image_path, std::move(meta), std::move(grid)};
}

}  // namespace lgsst::io
