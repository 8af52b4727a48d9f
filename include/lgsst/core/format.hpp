#pragma once
/// \file Numbers in messages and files, the library's two formatters: format_number (the shortest
/// text that reads back to the same double: messages, problem and result files, benchmark logs) and
/// format_significant (a few significant digits, for people: explanations, picture labels, progress
/// lines); and printable(), for user text (a key, a file name) quoted in a message.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace lgsst {

/// Shortest text that reads back to the same double ("0.1", "1e+300"); "inf", "-inf", "nan".
inline std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// `digits` significant digits ("6", "1.25", "13.6"); "inf", "-inf", "nan".
inline std::string format_significant(double v, int digits = 4) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// `text` with every control character (U+0000-U+001F, U+007F) written as JSON writes it, `\u0000`:
/// a message is a C string to what() and a line on a terminal, and a raw NUL would end it there.
inline std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b == 0x7f) {
      constexpr char hex[] = "0123456789abcdef";
      out += "\\u00";
      out += hex[b >> 4];
      out += hex[b & 15];
    } else {
      out += c;
    }
  }
  return out;
}

/// The first control character of `line` (as printable() counts them) that is not in `allowed`, or
/// nullptr. The readers that quote a line's text in their messages (map YAML, signal CSV) refuse such
/// a line, so that none of those messages can be cut short.
inline const char* first_control_character(std::string_view line, std::string_view allowed = {}) {
  for (const char& c : line) {
    const auto b = static_cast<unsigned char>(c);
    if ((b < 0x20 || b == 0x7f) && allowed.find(c) == std::string_view::npos) return &c;
  }
  return nullptr;
}

}  // namespace lgsst
