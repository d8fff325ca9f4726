// Plan exports: documented JSON, mapf-visualizer lines, and the viewer page.
#include "mawpf/io/plan_export.hpp"

#include <nlohmann/json.hpp>

#include "mawpf/util/error.hpp"
#include "mawpf/model/instance.hpp"

namespace mawpf {

namespace {

using json = nlohmann::ordered_json;  // keys in the documented order

constexpr std::uint8_t kUnknown = 0xFF;  // how parse_result marks bad headings and speeds

// Never throws on odd bytes in file names or messages: invalid UTF-8 is replaced.
std::string dump(const json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool heading_known(const AgentState& s, const ModelParams& p) {
  return s.heading != kUnknown && s.heading < p.num_headings();
}

// Degrees as an integer when whole (90), else a double (22.5).
json degrees_json(int heading, int trot) {
  if ((heading * 90) % trot == 0) return heading * 90 / trot;
  return heading_degrees(heading, trot);
}

// [x, y, theta, v] with null for the parts the file had out of the model.
json state_json(const AgentState& s, const Grid& grid, const ModelParams& p) {
  json out = json::array();
  if (s.cell >= 0) {
    out.push_back(grid.x(s.cell));
    out.push_back(grid.y(s.cell));
  } else {
    out.push_back(nullptr);
    out.push_back(nullptr);
  }
  out.push_back(heading_known(s, p) ? degrees_json(s.heading, p.trot) : json(nullptr));
  out.push_back(s.speed == kUnknown ? json(nullptr) : json(s.speed));
  return out;
}

json model_json(const ModelParams& p) {
  return {{"vmax", p.vmax}, {"trot", p.trot}, {"follower", to_string(p.follower)}};
}

// The key's value as read, or "" when the result file has no such key.
std::string key_or_empty(const ResultFile& r, const std::string& key) {
  const auto it = r.keys.find(key);
  return it == r.keys.end() ? std::string() : it->second;
}

}  // namespace

std::vector<long long> agent_costs(const ResultFile& r) {
  std::vector<long long> costs(r.starts.size(), -1);
  if (r.plan.empty()) return costs;
  const std::size_t last = r.plan.size() - 1;
  for (std::size_t i = 0; i < costs.size() && i < r.goals.size(); ++i) {
    if (r.plan[last].size() <= i || r.plan[last][i] != r.goals[i]) continue;
    std::size_t t = last;
    while (t > 0 && r.plan[t - 1].size() > i && r.plan[t - 1][i] == r.goals[i]) --t;
    costs[i] = static_cast<long long>(t);
  }
  return costs;
}

std::string export_plan_json(const ResultFile& r, const Grid& grid) {
  const ModelParams& p = r.params;
  const std::vector<long long> costs = agent_costs(r);
  json agents = json::array();
  for (std::size_t i = 0; i < r.starts.size(); ++i) {
    json states = json::array();
    for (const Config& q : r.plan) states.push_back(state_json(q[i], grid, p));
    agents.push_back({{"id", i},
                      {"start", state_json(r.starts[i], grid, p)},
                      // lifelong results (SPEC 8) have no goals
                      {"goal", i < r.goals.size() ? state_json(r.goals[i], grid, p) : json(nullptr)},
                      {"cost", costs[i] < 0 ? json(nullptr) : json(costs[i])},
                      {"states", std::move(states)}});
  }
  json doc = {{"format", "mawpf-plan"},
              {"version", 1},
              {"map_file", r.map_file},
              {"width", grid.width()},
              {"height", grid.height()},
              {"solver", r.solver},
              {"solved", r.solved},
              {"status", key_or_empty(r, "status")},
              {"soc", r.soc},
              {"soc_lb", r.soc_lb},
              {"makespan", r.makespan},
              {"comp_time_ms", r.comp_time_ms},
              {"model", model_json(p)},
              {"num_agents", r.starts.size()},
              {"num_steps", r.plan.size()},
              {"agents", std::move(agents)}};
  return dump(doc) + "\n";
}

namespace {

// mapf-visualizer's names for our cardinal directions 0=E, 1=N, 2=W, 3=S
// (row 0 at the top, so north is y decreasing).
constexpr const char* kOrientation[4] = {"X_PLUS", "Y_MINUS", "X_MINUS", "Y_PLUS"};

// Nearest cardinal direction of heading h; ties go to `previous` when it is
// one of the two candidates, else to the lower (counter-clockwise-earlier) one.
int round_to_cardinal(int heading, int trot, int previous) {
  const int lower = heading / trot, upper = (lower + 1) % 4, rest = heading % trot;
  if (2 * rest < trot) return lower;
  if (2 * rest > trot) return upper;
  return previous == upper ? upper : lower;
}

}  // namespace

std::string export_mapf_visualizer(const ResultFile& r, const Grid& grid, const std::string& source,
                                   bool orientation) {
  if (r.plan.empty())
    throw InputError(source, 0, "the result has no plan (solved=0): nothing to export");
  const int trot = r.params.trot;
  std::vector<int> previous(r.starts.size(), -1);
  std::string out;
  for (std::size_t t = 0; t < r.plan.size(); ++t) {
    out += std::to_string(t) + ":";
    for (std::size_t i = 0; i < r.plan[t].size(); ++i) {
      const AgentState& s = r.plan[t][i];
      const int line = r.solution_first_line > 0 ? r.solution_first_line + static_cast<int>(t) : 0;
      if (s.cell < 0) {
        throw InputError(
            source, line,
            "agent " + std::to_string(i) + " is off the map at step " + std::to_string(t));
      }
      out += '(';  // appended piecewise: `"(" + std::to_string(..)` trips GCC 12's -Wrestrict
      out += std::to_string(grid.x(s.cell));
      out += ',';
      out += std::to_string(grid.y(s.cell));
      if (orientation) {
        if (!heading_known(s, r.params)) {
          throw InputError(source, line,
                           "agent " + std::to_string(i) +
                               " has a heading off the Trot grid at step " + std::to_string(t));
        }
        previous[i] = round_to_cardinal(s.heading, trot, previous[i]);
        out += ',';
        out += kOrientation[previous[i]];
      }
      out += "),";
    }
    out += "\n";
  }
  return out;
}

namespace {

// Packs a state into one integer: (cell * H' + h) * V' + v with H' = 4*Trot+1
// and V' = Vmax+2; the last heading and speed slots mean "out of the model".
// Off-map states are -1.
class StatePacker {
 public:
  explicit StatePacker(const ModelParams& p)
      : headings_(p.num_headings()), speeds_(p.vmax + 2), vmax_(p.vmax) {}
  long long pack(const AgentState& s) const {
    if (s.cell < 0) return -1;
    const long long h = s.heading < headings_ ? s.heading : headings_;
    const long long v = s.speed <= vmax_ ? s.speed : vmax_ + 1;
    return (static_cast<long long>(s.cell) * (headings_ + 1) + h) * speeds_ + v;
  }
  json pack_all(const Config& q) const {
    json out = json::array();
    for (const AgentState& s : q) out.push_back(pack(s));
    return out;
  }

 private:
  int headings_, speeds_, vmax_;
};

json violation_json(const std::optional<Violation>& v, const Grid& grid) {
  if (!v) return nullptr;
  json cell = nullptr;
  if (v->cell >= 0) cell = json::array({grid.x(v->cell), grid.y(v->cell)});
  return {{"step", v->step},
          {"agents", v->agents},
          {"cell", cell},
          {"rule", v->rule},
          {"message", v->message}};
}

json map_rows(const Grid& grid) {
  json rows = json::array();
  for (int y = 0; y < grid.height(); ++y) {
    std::string row(static_cast<std::size_t>(grid.width()), '@');
    for (int x = 0; x < grid.width(); ++x) {
      if (grid.passable(x, y)) row[static_cast<std::size_t>(x)] = '.';
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// Replaces the first `marker` in `page` by `text` (the marker must exist).
void fill(std::string& page, std::string_view marker, std::string_view text) {
  const auto pos = page.find(marker);
  if (pos != std::string::npos) page.replace(pos, marker.size(), text);
}

}  // namespace

namespace {

// Cells as [x, y] (null for none) so that the page needs no cell arithmetic.
json cell_json(int cell, const Grid& grid) {
  if (cell < 0) return nullptr;
  return json::array({grid.x(cell), grid.y(cell)});
}

json lifelong_json(const ResultFile& r, const Grid& grid, const LifelongView* view) {
  if (!r.lifelong) return nullptr;
  json doc = {{"tasks_finished", key_or_empty(r, "tasks_finished")},
              {"throughput", key_or_empty(r, "throughput")},
              {"has_tasks", view != nullptr}};
  if (!view) return doc;
  json first = json::array(), finishes = json::array();
  for (int c : view->first_task_cell) first.push_back(cell_json(c, grid));
  for (const auto& f : view->finishes) finishes.push_back({f.t, f.agent, cell_json(f.next_cell, grid)});
  doc["first"] = std::move(first);
  doc["finishes"] = std::move(finishes);
  return doc;
}

}  // namespace

std::string viewer_data_json(const ResultFile& r, const Grid& grid,
                             const std::optional<Violation>& violation, const std::string& title,
                             const LifelongView* lifelong) {
  const StatePacker packer(r.params);
  // Without a plan the page shows the start configuration as its only step.
  json states = json::array();
  for (const Config& q : r.plan) {
    for (const AgentState& s : q) states.push_back(packer.pack(s));
  }
  if (r.plan.empty()) states = packer.pack_all(r.starts);
  json doc = {{"version", 1},
              {"title", title},
              {"map_file", r.map_file},
              {"solver", r.solver},
              {"solved", r.solved},
              {"status", key_or_empty(r, "status")},
              {"has_plan", !r.plan.empty()},
              {"soc", r.soc},
              {"soc_lb", r.soc_lb},
              {"makespan", r.makespan},
              {"comp_time_ms", r.comp_time_ms},
              {"vmax", r.params.vmax},
              {"trot", r.params.trot},
              {"follower", to_string(r.params.follower)},
              {"width", grid.width()},
              {"height", grid.height()},
              {"map", map_rows(grid)},
              {"n", r.starts.size()},
              {"steps", r.plan.empty() ? 1 : r.plan.size()},
              {"starts", packer.pack_all(r.starts)},
              {"goals", packer.pack_all(r.goals)},
              {"costs", agent_costs(r)},
              {"states", std::move(states)},
              {"violation", violation_json(violation, grid)},
              {"lifelong", lifelong_json(r, grid, lifelong)}};
  return dump(doc);
}

std::string render_viewer_html(const ResultFile& r, const Grid& grid,
                               const std::optional<Violation>& violation,
                               const std::string& title, const LifelongView* lifelong) {
  // '<' only occurs inside JSON strings, where \u003c means the same: the
  // data can then never close its <script> element.
  std::string data;
  for (char c : viewer_data_json(r, grid, violation, title, lifelong)) {
    if (c == '<') {
      data += "\\u003c";
    } else {
      data += c;
    }
  }
  std::string page(viewer_assets::index_html());
  fill(page, "/*MAWPF:CSS*/", viewer_assets::style_css());
  fill(page, "/*MAWPF:JS*/", viewer_assets::viewer_js());
  fill(page, "/*MAWPF:DATA*/", data);
  return page;
}

}  // namespace mawpf
