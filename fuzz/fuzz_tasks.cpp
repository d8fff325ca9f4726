// libFuzzer harness: the task-file reader (SPEC 8) against a fixed 8 x 4 map,
// and the lifelong validator's assignment rule on the tasks it accepts (three
// agents over a fixed 6-step plan): a TaskList and a report, or one InputError.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mawpf/io/tasks.hpp"
#include "mawpf/model/grid.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/util/error.hpp"
#include "mawpf/validate/lifelong_validator.hpp"

namespace {

struct Fixture {
  std::shared_ptr<const mawpf::Grid> grid;
  mawpf::Instance instance;
  std::vector<mawpf::Config> plan;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture out;
    out.grid = std::make_shared<const mawpf::Grid>(
        mawpf::parse_map("type octile\nheight 4\nwidth 8\nmap\n........\n.@@..@@.\n........\n@......@\n", "f.map"));
    const mawpf::Config starts = {{out.grid->cell(0, 0), 0, 0}, {out.grid->cell(7, 2), 0, 0},
                                  {out.grid->cell(3, 3), 0, 0}};
    out.instance = mawpf::make_instance(out.grid, mawpf::ModelParams{}, starts, starts);
    // Agent 0 drives east along the top row (a step moves by the speed it
    // starts with) and stops at (4,0); the others rest.
    mawpf::Config q = starts;
    out.plan.push_back(q);
    const int xs[] = {0, 1, 3, 4, 4}, speeds[] = {1, 2, 1, 0, 0};
    for (int k = 0; k < 5; ++k) {
      q[0] = {out.grid->cell(xs[k], 0), 0, static_cast<std::uint8_t>(speeds[k])};
      out.plan.push_back(q);
    }
    return out;
  }();
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Fixture& f = fixture();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mawpf::TaskList tasks = mawpf::parse_tasks(text, "fuzz.tasks", *f.grid);
    (void)mawpf::validate_lifelong_plan(f.instance, f.plan, tasks.cells);
  } catch (const mawpf::InputError&) {
  }
  return 0;
}
