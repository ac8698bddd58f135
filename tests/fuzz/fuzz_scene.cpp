// libFuzzer target: the scene parser. Any text must either parse or throw balloon::InvalidInput
// (whose message is printable ASCII); a scene that parses must print (scene_to_json) to a scene
// that parses to the same text.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/io/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const balloon::Scene s = balloon::parse_scene(text, "fuzz.json");
    const std::string printed = balloon::scene_to_json(s);
    const balloon::Scene again = balloon::parse_scene(printed, "fuzz.json");
    if (balloon::scene_to_json(again) != printed) std::abort();
  } catch (const balloon::InvalidInput& e) {
    // The message quotes the input as printable ASCII only.
    for (const char* c = e.what(); *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20 || static_cast<unsigned char>(*c) > 0x7e) std::abort();
  }
  return 0;
}
