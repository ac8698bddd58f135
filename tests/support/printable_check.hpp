#pragma once
// What every balloon message must be, whatever bytes its input held: printable ASCII only.

#include <string_view>

namespace balloon::test {

/// True when every byte of s is printable ASCII (0x20 to 0x7e).
inline bool printable_ascii(std::string_view s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c > 0x7e) return false;
  }
  return true;
}

}  // namespace balloon::test
