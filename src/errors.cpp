// The error classes are header-only; this unit anchors the balloon_core library and holds the
// escaping of input quoted in messages.
#include "balloon/errors.hpp"

namespace balloon {
namespace detail {
// Keeps the vtables of the hierarchy in one object file.
void anchor_errors() {}
}  // namespace detail

namespace {
void append_hex(std::string& out, unsigned char c) {
  static const char digits[] = "0123456789abcdef";
  out += "\\x";
  out += digits[c >> 4];
  out += digits[c & 15];
}

/// Length of the well-formed UTF-8 sequence of a printable character (>= U+00A0) at s[i], or 0.
std::size_t printable_utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const auto cont = [&](std::size_t k) { return i + k < s.size() && (b(k) & 0xc0) == 0x80; };
  const unsigned char c = b(0);
  if (c >= 0xc2 && c <= 0xdf && cont(1)) return b(0) == 0xc2 && b(1) < 0xa0 ? 0 : 2;  // C1 controls
  if (c >= 0xe0 && c <= 0xef && cont(1) && cont(2)) {
    if (c == 0xe0 && b(1) < 0xa0) return 0;   // overlong
    if (c == 0xed && b(1) >= 0xa0) return 0;  // surrogates
    return 3;
  }
  if (c >= 0xf0 && c <= 0xf4 && cont(1) && cont(2) && cont(3)) {
    if (c == 0xf0 && b(1) < 0x90) return 0;   // overlong
    if (c == 0xf4 && b(1) >= 0x90) return 0;  // beyond U+10FFFF
    return 4;
  }
  return 0;
}
}  // namespace

std::string printable(std::string_view bytes, std::size_t max_len) {
  const std::size_t n = bytes.size() < max_len ? bytes.size() : max_len;
  std::string out;
  out.reserve(n + 8);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c >= 0x20 && c < 0x7f) out += static_cast<char>(c);
    else append_hex(out, c);
  }
  if (n < bytes.size()) out += "...";
  return out;
}

std::string terminal_safe(std::string_view message) {
  std::string out;
  out.reserve(message.size());
  for (std::size_t i = 0; i < message.size();) {
    const auto c = static_cast<unsigned char>(message[i]);
    if (c == '\n' || (c >= 0x20 && c < 0x7f)) {
      out += static_cast<char>(c);
      ++i;
    } else if (const std::size_t len = c >= 0x80 ? printable_utf8_length(message, i) : 0; len > 0) {
      out.append(message.substr(i, len));
      i += len;
    } else {
      append_hex(out, c);
      ++i;
    }
  }
  return out;
}

}  // namespace balloon
