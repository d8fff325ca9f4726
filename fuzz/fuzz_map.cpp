// libFuzzer harness: the map reader (SPEC 6). Any input ends as a Grid or as
// one InputError; a crash, a sanitizer report or another exception is a find.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mawpf/model/grid.hpp"
#include "mawpf/util/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mawpf::Grid grid = mawpf::parse_map(text, "fuzz.map");
    (void)grid.components();
  } catch (const mawpf::InputError&) {
  }
  return 0;
}
