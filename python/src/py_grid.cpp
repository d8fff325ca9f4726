// mawpf.Grid (from a map file, a list of strings or a boolean array), the
// state arrays, in-memory scenarios and mawpf.generate.
#include <cmath>
#include <filesystem>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "cli/cli_common.hpp"
#include "cli/cli_internal.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/util/error.hpp"

namespace mawpf::python {

namespace {

constexpr const char* kRowsSource = "grid rows";

std::shared_ptr<Grid> grid_from_rows(const std::vector<std::string>& rows, const std::string& name) {
  if (rows.empty() || rows[0].empty()) throw InputError(kRowsSource, 0, "the map has no cells");
  const int width = static_cast<int>(rows[0].size());
  std::vector<std::uint8_t> passable;
  passable.reserve(rows.size() * rows[0].size());
  for (std::size_t y = 0; y < rows.size(); ++y) {
    const int line = static_cast<int>(y) + 1;
    if (static_cast<int>(rows[y].size()) != width) {
      throw InputError(kRowsSource, line, "row has " + std::to_string(rows[y].size()) +
                                              " characters, expected " + std::to_string(width));
    }
    for (std::size_t x = 0; x < rows[y].size(); ++x) {
      const char c = rows[y][x];
      const bool open = c == '.' || c == 'G' || c == 'S';
      if (!open && c != '@' && c != 'O' && c != 'T' && c != 'W') {
        throw InputError(kRowsSource, line, "invalid map character '" + std::string(1, c) + "' at column " +
                                                std::to_string(x) + " (passable: . G S, blocked: @ O T W)");
      }
      passable.push_back(open ? 1 : 0);
    }
  }
  return std::make_shared<Grid>(width, static_cast<int>(rows.size()), std::move(passable), name);
}

std::shared_ptr<Grid> grid_from_array(const py::array_t<bool, py::array::c_style | py::array::forcecast>& cells,
                                      const std::string& name) {
  if (cells.ndim() != 2 || cells.shape(0) < 1 || cells.shape(1) < 1) {
    throw InputError("grid array", 0, "expected a non-empty 2-D array (rows, columns) of booleans");
  }
  const auto view = cells.unchecked<2>();
  std::vector<std::uint8_t> passable;
  passable.reserve(static_cast<std::size_t>(cells.size()));
  for (py::ssize_t y = 0; y < cells.shape(0); ++y) {
    for (py::ssize_t x = 0; x < cells.shape(1); ++x) passable.push_back(view(y, x) ? 1 : 0);
  }
  return std::make_shared<Grid>(static_cast<int>(cells.shape(1)), static_cast<int>(cells.shape(0)),
                                std::move(passable), name);
}

py::array_t<bool> passable_array(const Grid& grid) {
  py::array_t<bool> out({grid.height(), grid.width()});
  auto view = out.mutable_unchecked<2>();
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) view(y, x) = grid.passable(x, y);
  }
  return out;
}

template <typename T>
py::array fill_states(const std::vector<Config>& plan, std::size_t agents, const Grid& grid, int trot) {
  py::array_t<T> out({plan.size(), agents, std::size_t{4}});
  auto view = out.template mutable_unchecked<3>();
  for (std::size_t t = 0; t < plan.size(); ++t) {
    for (std::size_t i = 0; i < agents; ++i) {
      const AgentState& s = plan[t][i];
      view(t, i, 0) = static_cast<T>(grid.x(s.cell));
      view(t, i, 1) = static_cast<T>(grid.y(s.cell));
      view(t, i, 2) = static_cast<T>(heading_degrees(s.heading, trot));
      view(t, i, 3) = static_cast<T>(s.speed);
    }
  }
  return out;
}

// One array of rows (x, y[, degrees]) -> (x, y, degrees or none) per agent.
void read_rows(const py::array_t<double>& rows, const char* what, std::vector<ScenarioEntry>& entries,
               bool is_start) {
  if (rows.ndim() != 2 || rows.shape(1) < 2 || rows.shape(1) > 4) {
    throw InputError(what, 0, "expected an array of shape (agents, 2), (agents, 3) or (agents, 4): "
                              "x, y[, heading degrees[, v = 0]]");
  }
  if (static_cast<std::size_t>(rows.shape(0)) != entries.size()) {
    throw InputError(what, 0, "starts and goals differ in length");
  }
  const auto view = rows.unchecked<2>();
  for (py::ssize_t i = 0; i < rows.shape(0); ++i) {
    const double x = view(i, 0), y = view(i, 1);
    if (x != std::floor(x) || y != std::floor(y) || std::abs(x) > 1e9 || std::abs(y) > 1e9) {
      throw InputError(what, static_cast<int>(i) + 1, "x and y must be whole numbers");
    }
    ScenarioEntry& e = entries[static_cast<std::size_t>(i)];
    (is_start ? e.sx : e.gx) = static_cast<int>(x);
    (is_start ? e.sy : e.gy) = static_cast<int>(y);
    if (rows.shape(1) >= 3) (is_start ? e.start_degrees : e.goal_degrees) = view(i, 2);
    if (rows.shape(1) == 4 && view(i, 3) != 0) {
      throw InputError(what, static_cast<int>(i) + 1, "v must be 0 (agents start and end at rest)");
    }
  }
}

}  // namespace

py::array states_array(const std::vector<Config>& plan, std::size_t agents, const Grid& grid, int trot) {
  if (90 % trot == 0) return fill_states<std::int32_t>(plan, agents, grid, trot);
  return fill_states<double>(plan, agents, grid, trot);
}

py::array config_array(const Config& config, const Grid& grid, int trot) {
  py::array all = states_array({config}, config.size(), grid, trot);
  return all[py::int_(0)];
}

Scenario scenario_from_arrays(const py::array_t<double>& starts, const py::array_t<double>& goals,
                              const Grid& grid) {
  Scenario scenario{"starts/goals", {}};
  if (starts.ndim() < 1 || starts.shape(0) < 1) throw InputError("starts", 0, "no agents");
  scenario.entries.resize(static_cast<std::size_t>(starts.shape(0)));
  read_rows(starts, "starts", scenario.entries, true);
  read_rows(goals, "goals", scenario.entries, false);
  // Both headings or none, as in a scenario line (9 or 11 fields).
  if ((starts.shape(1) == 2) != (goals.shape(1) == 2)) {
    throw InputError("starts/goals", 0, "give headings for both starts and goals or for neither");
  }
  for (std::size_t i = 0; i < scenario.entries.size(); ++i) {
    ScenarioEntry& e = scenario.entries[i];
    e.line = static_cast<int>(i) + 1;
    e.map_name = grid.name();
    e.map_width = grid.width();
    e.map_height = grid.height();
  }
  return scenario;
}

void bind_grid(py::module_& m) {
  py::class_<Grid, std::shared_ptr<Grid>>(m, "Grid", "A grid map: cell (x, y), x the column, y the row (0 = top).")
      .def(py::init(&grid_from_rows), py::arg("rows"), py::arg("name") = "",
           "Map from rows of MovingAI characters (passable: . G S, blocked: @ O T W).")
      .def(py::init(&grid_from_array), py::arg("passable"), py::arg("name") = "",
           "Map from a 2-D boolean array indexed [row, column], True = passable.")
      .def_static(
          "load", [](const std::filesystem::path& path) { return std::make_shared<Grid>(load_map(path.string())); },
          py::arg("path"), "Reads a MovingAI map file.")
      .def_property_readonly("width", &Grid::width)
      .def_property_readonly("height", &Grid::height)
      .def_property_readonly("name", &Grid::name)
      .def_property_readonly("passable", &passable_array, "Boolean array [row, column], True = passable.")
      .def("__repr__", [](const Grid& g) {
        return "<mawpf.Grid " + std::to_string(g.width()) + "x" + std::to_string(g.height()) +
               (g.name().empty() ? "" : " " + g.name()) + ">";
      });

  m.def(
      "_generate",
      [](std::shared_ptr<Grid> grid, int agents, std::uint64_t seed, int vmax, int trot, const std::string& output) {
        // The checks and calls of `mawpf gen` (cli_gen_validate.cpp).
        if (agents < 1) throw cli::UsageError("-N must be at least 1");
        const ModelParams params = cli::ModelFlags{vmax, trot, "forbid"}.to_params();
        Instance instance;
        {
          py::gil_scoped_release release;
          instance = generate_instance(grid, agents, params, seed);
          if (!output.empty()) {
            cli::write_text_file(output, format_scenario(instance, start_distances_low_memory(instance, 2)));
          }
        }
        return py::make_tuple(config_array(instance.starts, *grid, trot), config_array(instance.goals, *grid, trot));
      },
      py::arg("grid"), py::arg("agents"), py::arg("seed"), py::arg("vmax"), py::arg("trot"), py::arg("output"));
}

}  // namespace mawpf::python
