// libFuzzer harness: the result reader and the validator on what it reads
// (SPEC 6 and 7): a verdict or one InputError, never a crash.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "mawpf/io/result_io.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/util/error.hpp"
#include "mawpf/validate/validator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto grid = std::make_shared<const mawpf::Grid>(
      mawpf::parse_map("type octile\nheight 3\nwidth 6\nmap\n......\n.@@@@.\n......\n", "f.map"));
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mawpf::ResultFile result = mawpf::parse_result(text, "fuzz.txt", *grid);
    const mawpf::Instance instance = mawpf::make_instance(grid, result.params, result.starts, result.goals);
    (void)mawpf::validate_result(instance, result);
  } catch (const mawpf::InputError&) {
  }
  return 0;
}
