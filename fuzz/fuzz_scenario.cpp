// libFuzzer harness: the scenario reader and the instance built from it
// against a fixed 8 x 4 map (SPEC 6): an Instance or one InputError.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "mawpf/io/scenario.hpp"
#include "mawpf/model/grid.hpp"
#include "mawpf/util/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto grid = std::make_shared<const mawpf::Grid>(
      mawpf::parse_map("type octile\nheight 4\nwidth 8\nmap\n........\n.@@..@@.\n........\n@......@\n", "f.map"));
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mawpf::Scenario scenario = mawpf::parse_scenario(text, "fuzz.scen");
    const int n = static_cast<int>(std::min<std::size_t>(scenario.entries.size(), 30));
    for (const int trot : {1, 2, 3}) {
      mawpf::ModelParams params;
      params.trot = trot;
      (void)mawpf::build_instance(grid, scenario, n, params, 1);
    }
  } catch (const mawpf::InputError&) {
  }
  return 0;
}
