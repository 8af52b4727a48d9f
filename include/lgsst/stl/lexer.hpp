#pragma once
/// \file Tokenizer of the specification language (docs/formats.md section 1).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "lgsst/core/error.hpp"

namespace lgsst::stl {

/// Token kinds; keywords (F, until, inf, abs, ...) are Ident tokens recognised by the parser.
enum class Tok : std::uint8_t {
  End,
  Ident,
  Number,
  LParen,
  RParen,
  LBracket,
  RBracket,
  Comma,
  Colon,
  Bang,   ///< !
  AndOp,  ///< & &&
  OrOp,   ///< | ||
  Arrow,  ///< ->
  Plus,
  Minus,
  Star,
  Slash,
  Ge,
  Gt,
  Le,
  Lt,
};

/// One token with its text (a view into the source), value (numbers) and 1-based position.
struct Token {
  Tok kind = Tok::End;
  std::string_view text;
  double number = 0.0;
  std::uint32_t line = 1;
  std::uint32_t column = 1;
  std::size_t match = static_cast<std::size_t>(-1);  ///< LParen: index of its RParen (-1 when unmatched)
};

/// How a token is named in error messages: `'x'`, or `end of input`.
inline std::string describe(const Token& t) {
  if (t.kind == Tok::End) return "end of input";
  return "'" + std::string(t.text) + "'";
}

namespace detail {

/// Rough decimal exponent of a number's text ("123e4" -> 6, "0.001" -> -3): tells overflow from underflow.
inline long decimal_magnitude(std::string_view s) {
  std::size_t i = 0;
  long mag = 0;
  bool seen = false;  // a non-zero digit
  for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
    if (s[i] != '0') seen = true;
    if (seen) ++mag;
  }
  if (seen) --mag;
  if (i < s.size() && s[i] == '.') {
    ++i;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
      if (!seen) {
        --mag;
        if (s[i] != '0') seen = true;
      }
    }
  }
  if (!seen) return -1;  // zero
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    const bool neg = i < s.size() && s[i] == '-';
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    long e = 0;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) e = std::min(e * 10 + (s[i] - '0'), 100000L);
    mag += neg ? -e : e;
  }
  return mag;
}

constexpr bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
constexpr bool is_ident_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
constexpr bool is_ident(char c) {
  return is_ident_start(c) || is_digit(c);
}
constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

/// Reads the number at text[i] ("12", "1.5", ".5", "2e-3") into t; returns the index after it.
inline std::size_t lex_number(std::string_view text, std::size_t i, Token& t) {
  const std::size_t n = text.size();
  const std::size_t start = i;
  while (i < n && is_digit(text[i])) ++i;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && is_digit(text[i])) ++i;
  }
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < n && (text[j] == '+' || text[j] == '-')) ++j;
    if (j < n && is_digit(text[j])) {
      i = j;
      while (i < n && is_digit(text[i])) ++i;
    }
  }
  t.kind = Tok::Number;
  const std::string_view lex = text.substr(start, i - start);
  // from_chars does not accept a leading '.', so read ".5" as "0.5".
  std::string buf = lex.front() == '.' ? "0" + std::string(lex) : std::string(lex);
  const auto r = std::from_chars(buf.data(), buf.data() + buf.size(), t.number);
  if (r.ec == std::errc::result_out_of_range && decimal_magnitude(buf) < 0) {
    t.number = 0.0;  // underflow to zero is harmless
  } else if (r.ec != std::errc() || r.ptr != buf.data() + buf.size() || !std::isfinite(t.number)) {
    throw SpecError(t.line, t.column, "number '" + std::string(lex) + "' is out of range");
  }
  return i;
}

/// Reads the operator or punctuation at text[i] into t.kind; returns the index after it. Throws
/// SpecError for '=' (with the comparisons that exist) and any character outside the language.
inline std::size_t lex_symbol(std::string_view text, std::size_t i, Token& t) {
  struct Single {
    char c;
    Tok kind;
  };
  static constexpr Single kSingles[] = {
      {'(', Tok::LParen}, {')', Tok::RParen}, {'[', Tok::LBracket}, {']', Tok::RBracket}, {',', Tok::Comma},
      {':', Tok::Colon},  {'!', Tok::Bang},   {'+', Tok::Plus},     {'*', Tok::Star},     {'/', Tok::Slash}};
  const char c = text[i++];
  const bool more = i < text.size();
  const char next = more ? text[i] : '\0';
  for (const Single& s : kSingles) {
    if (s.c != c) continue;
    t.kind = s.kind;
    return i;
  }
  switch (c) {
    case '&':  // & or &&
      t.kind = Tok::AndOp;
      return next == '&' ? i + 1 : i;
    case '|':  // | or ||
      t.kind = Tok::OrOp;
      return next == '|' ? i + 1 : i;
    case '-':  // - or ->
      t.kind = next == '>' ? Tok::Arrow : Tok::Minus;
      return next == '>' ? i + 1 : i;
    case '>':
      t.kind = next == '=' ? Tok::Ge : Tok::Gt;
      return next == '=' ? i + 1 : i;
    case '<':
      t.kind = next == '=' ? Tok::Le : Tok::Lt;
      return next == '=' ? i + 1 : i;
    case '=':
      throw SpecError(t.line, t.column,
                      next == '=' ? "unexpected '==': comparisons are '<=', '<', '>=' and '>'"
                                  : "unexpected '=': comparisons are '<=', '<', '>=' and '>'");
    default: {
      const auto byte = static_cast<unsigned char>(c);
      std::string shown = byte >= 0x20 && byte < 0x7f
                              ? "'" + std::string(1, c) + "'"
                              : "byte 0x" + std::string(1, "0123456789abcdef"[byte >> 4]) +
                                    std::string(1, "0123456789abcdef"[byte & 15]);
      throw SpecError(t.line, t.column, "unexpected character " + shown);
    }
  }
}

}  // namespace detail

/// Split `text` into tokens (the last one is End); throws SpecError on a character outside the language.
inline std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> out;
  std::vector<std::size_t> open;  // indices of unmatched '(' tokens
  std::uint32_t line = 1;
  std::size_t line_start = 0;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (true) {
    for (; i < n && detail::is_space(text[i]); ++i) {
      if (text[i] != '\n') continue;
      ++line;
      line_start = i + 1;
    }
    Token t;
    t.line = line;
    t.column = static_cast<std::uint32_t>(i - line_start + 1);
    if (i >= n) {
      t.kind = Tok::End;
      t.text = text.substr(n);
      out.push_back(t);
      break;
    }
    const char c = text[i];
    const std::size_t start = i;
    if (detail::is_ident_start(c)) {
      while (i < n && detail::is_ident(text[i])) ++i;
      t.kind = Tok::Ident;
    } else if (detail::is_digit(c) || (c == '.' && i + 1 < n && detail::is_digit(text[i + 1]))) {
      i = detail::lex_number(text, i, t);
    } else {
      i = detail::lex_symbol(text, i, t);
    }
    t.text = text.substr(start, i - start);
    if (t.kind == Tok::LParen) open.push_back(out.size());
    if (t.kind == Tok::RParen && !open.empty()) {
      out[open.back()].match = out.size();
      open.pop_back();
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace lgsst::stl
