// printable() and terminal_safe() (errors.hpp): input quoted in messages cannot reach a terminal as
// control characters. Checked byte by byte, against a decoder written here, and against the C
// library's own UTF-8 decoder (mbrtowc in C.UTF-8).
#include <catch2/catch.hpp>
#include <clocale>
#include <cwchar>
#include <locale.h>
#include <random>
#include <string>

#include "balloon/errors.hpp"
#include "support/printable_check.hpp"

using namespace balloon;

namespace {

/// The inverse of printable() on text without a "..." tail: \\ \n \r \t \xHH.
std::string unescape(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\') {
      out += s[i];
      continue;
    }
    REQUIRE(i + 1 < s.size());
    const char c = s[++i];
    if (c == '\\') out += '\\';
    else if (c == 'n') out += '\n';
    else if (c == 'r') out += '\r';
    else if (c == 't') out += '\t';
    else {
      REQUIRE(c == 'x');
      REQUIRE(i + 2 < s.size());
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    }
  }
  return out;
}


std::string random_bytes(std::mt19937& rng, size_t max_len) {
  std::uniform_int_distribution<size_t> len(0, max_len);
  std::uniform_int_distribution<int> byte(0, 255);
  std::string s(len(rng), '\0');
  for (char& c : s) c = static_cast<char>(byte(rng));
  return s;
}

/// Code points of `s` by the C library in C.UTF-8; false if it is not well-formed UTF-8.
bool decode_utf8(const std::string& s, std::u32string& out) {
  locale_t utf8 = newlocale(LC_CTYPE_MASK, "C.UTF-8", static_cast<locale_t>(nullptr));
  REQUIRE(utf8 != static_cast<locale_t>(nullptr));
  const locale_t old = uselocale(utf8);
  std::mbstate_t st{};
  bool ok = true;
  out.clear();
  for (size_t i = 0; i < s.size() && ok;) {
    wchar_t w = 0;
    const size_t n = std::mbrtowc(&w, s.data() + i, s.size() - i, &st);
    if (n == static_cast<size_t>(-1) || n == static_cast<size_t>(-2)) {
      ok = false;
    } else {
      out += static_cast<char32_t>(w);
      i += n == 0 ? 1 : n;
    }
  }
  uselocale(old);
  freelocale(utf8);
  return ok;
}

}  // namespace

TEST_CASE("printable keeps printable ASCII and escapes every other byte", "[printable]") {
  CHECK(printable("cube.obj, line 3: 'v 1 2'") == "cube.obj, line 3: 'v 1 2'");
  CHECK(printable("\x1b[31mred\x1b[0m") == "\\x1b[31mred\\x1b[0m");
  CHECK(printable("a\r\nb\tc") == "a\\r\\nb\\tc");
  CHECK(printable(std::string("a\0b", 3)) == "a\\x00b");
  CHECK(printable("\xff\x80\x7f\x9b") == "\\xff\\x80\\x7f\\x9b");
  CHECK(printable("C:\\x1b") == "C:\\\\x1b");  // a backslash is doubled: the escapes are unambiguous
  CHECK(printable("\xc3\xa9t\xc3\xa9.obj") == "\\xc3\\xa9t\\xc3\\xa9.obj");  // UTF-8 too
  CHECK(printable("") == "");
}

TEST_CASE("printable quotes at most max_len bytes of its input, then '...'", "[printable]") {
  CHECK(printable("abcdef", 3) == "abc...");
  CHECK(printable("abc", 3) == "abc");
  CHECK(printable("abc", 0) == "...");
  CHECK(printable("", 0) == "");
  CHECK(printable("\x1b\x1b\x1b", 2) == "\\x1b\\x1b...");  // bytes of the input, not of the output
}

TEST_CASE("printable on every byte and on random bytes: printable ASCII that decodes back", "[printable]") {
  for (int c = 0; c < 256; ++c) {
    const std::string one(1, static_cast<char>(c));
    const std::string q = printable(one);
    INFO("byte " << c << " -> " << q);
    CHECK(test::printable_ascii(q));
    CHECK(unescape(q) == one);
    CHECK((q.size() == 1) == (c >= 0x20 && c <= 0x7e && c != '\\'));
  }
  std::mt19937 rng(20240611);
  for (int k = 0; k < 2000; ++k) {
    const std::string s = random_bytes(rng, 64);
    const std::string q = printable(s);
    REQUIRE(test::printable_ascii(q));
    REQUIRE(unescape(q) == s);
  }
}

TEST_CASE("terminal_safe keeps line feeds, printable ASCII and printable UTF-8, escapes the rest", "[printable]") {
  // Unchanged: what balloon's messages are made of, including what printable() escaped.
  for (const std::string ok : {"a.obj: line 2\n  - 3 holes", "quoted '\\x1b[31m' and C:\\\\dir",
                               "a face is 'n i1 \xe2\x80\xa6 in' (\xce\xbb = 1.2, \xf0\x9f\x8e\x88)", ""})
    CHECK(terminal_safe(ok) == ok);
  CHECK(terminal_safe("\x1b[2J\rx") == "\\x1b[2J\\x0dx");
  CHECK(terminal_safe("tab\there") == "tab\\x09here");
  CHECK(terminal_safe("\x7f") == "\\x7f");
  CHECK(terminal_safe("\xc2\x9b""31m") == "\\xc2\\x9b31m");      // C1 CSI as UTF-8
  CHECK(terminal_safe("\xc2\xa0") == "\xc2\xa0");                // U+00A0, the first printable after C1
  CHECK(terminal_safe("\x9b""31m") == "\\x9b31m");                // a lone 8-bit CSI byte
  CHECK(terminal_safe("\xe2\x80") == "\\xe2\\x80");              // truncated sequence
  CHECK(terminal_safe("\xc0\xaf") == "\\xc0\\xaf");              // overlong '/'
  CHECK(terminal_safe("\xed\xa0\x80") == "\\xed\\xa0\\x80");     // a UTF-16 surrogate
  CHECK(terminal_safe("\xf4\x90\x80\x80") == "\\xf4\\x90\\x80\\x80");  // beyond U+10FFFF
}

TEST_CASE("terminal_safe on random bytes: well-formed UTF-8 without control characters", "[printable]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 3);
  const std::string pieces[] = {"\n", "\xe2\x80\xa6", "\xc2\x9b", "\xf0\x9f\x8e\x88", "\x1b[", "\\x"};
  for (int k = 0; k < 2000; ++k) {
    std::string s = random_bytes(rng, 48);
    if (pick(rng) == 0) s += pieces[static_cast<size_t>(k) % 6] + random_bytes(rng, 8);
    const std::string t = terminal_safe(s);
    std::u32string cps;
    INFO(printable(s) << " -> " << printable(t));
    REQUIRE(decode_utf8(t, cps));
    for (const char32_t c : cps) REQUIRE((c == U'\n' || (c >= 0x20 && c < 0x7f) || c >= 0xa0));
    CHECK(t.size() >= s.size());  // escaping only lengthens: nothing is dropped
  }
}
