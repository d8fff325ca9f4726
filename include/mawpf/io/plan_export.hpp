#pragma once
// Plan exports (docs/viewer.md): the documented JSON format, Kei18's
// mapf-visualizer text format, and the self-contained HTML viewer page.
// All of them read a parsed result file; none of them judges the plan (the
// viewer is handed the validator's verdict by its caller).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mawpf/model/grid.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf {

// Cost of each agent (SPEC 5): the least t with Q_t'[i] = G[i] for every
// t' >= t. -1 when the plan does not end at the agent's goal or is empty.
std::vector<long long> agent_costs(const ResultFile& result);

// The JSON document of docs/viewer.md: model, map size, per-agent states
// [x, y, theta_degrees, v] per step, costs. Out-of-model values read from the
// file (off-map cell, heading off the Trot grid, speed out of range) are null.
std::string export_plan_json(const ResultFile& result, const Grid& grid);

// Lines "t:(x,y,X_PLUS),(x,y,Y_MINUS),...," as Kei18/mapf-visualizer reads
// them (orientation omitted when `orientation` is false). Non-cardinal
// headings are rounded to the nearest cardinal one; a tie goes to the
// agent's previous written orientation when it is one of the two, else to
// the counter-clockwise-earlier one. Throws InputError naming `source` when
// the result has no plan or a state cannot be written (off-map, bad heading).
std::string export_mapf_visualizer(const ResultFile& result, const Grid& grid,
                                   const std::string& source, bool orientation = true);

// What the viewer shows of a lifelong run (SPEC 8), recomputed by the
// validator: each agent's first task and every finish with the task it got.
struct LifelongView {
  std::vector<int> first_task_cell;  // per agent, -1: idle from the start
  struct Finish {
    int t, agent, next_cell;  // next_cell -1: the file ran out
  };
  std::vector<Finish> finishes;  // in time order
};

// The compact data the viewer page embeds (docs/viewer.md, "Embedded data").
std::string viewer_data_json(const ResultFile& result, const Grid& grid,
                             const std::optional<Violation>& violation, const std::string& title,
                             const LifelongView* lifelong = nullptr);

// One self-contained HTML page: the viewer's HTML, CSS and JS (embedded in
// the binary at build time) with the plan data inlined.
std::string render_viewer_html(const ResultFile& result, const Grid& grid,
                               const std::optional<Violation>& violation, const std::string& title,
                               const LifelongView* lifelong = nullptr);

// The viewer sources (viewer/*), embedded by the build (viewer/embed.cmake).
namespace viewer_assets {
std::string_view index_html();
std::string_view style_css();
std::string_view viewer_js();
}  // namespace viewer_assets

}  // namespace mawpf
