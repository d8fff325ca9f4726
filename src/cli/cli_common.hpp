#pragma once
// Helpers shared by the CLI subcommands.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mawpf/io/file_safety.hpp"
#include "mawpf/io/plan_export.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/io/tasks.hpp"

#include "mawpf/model/grid.hpp"
#include "mawpf/model/state.hpp"
#include "mawpf/validate/lifelong_validator.hpp"

namespace mawpf::cli {

// Every command's input bound (`--max-input-mb`, io/file_safety.hpp).
struct FileFlags {
  std::size_t max_input_mb = kDefaultMaxInputMb;
  std::size_t max_bytes() const { return max_input_mb << 20; }
};
void add_file_flags(CLI::App& app, FileFlags& flags);

std::shared_ptr<const Grid> load_shared_map(const std::string& path, const FileFlags& files = {});
Scenario load_scenario_file(const std::string& path, const FileFlags& files = {});
TaskList load_tasks_file(const std::string& path, const Grid& grid, const FileFlags& files = {});
ResultFile load_result_file(const std::string& path, const Grid& grid, const FileFlags& files = {});
// Writes text to `path`, replacing it whole or not at all (InputError when it
// cannot be written); `inputs` are the command's inputs, never overwritten.
void write_text_file(const std::string& path, const std::string& text,
                     const std::vector<std::string>& inputs = {});
// Model flags with range checks (UsageError).
struct ModelFlags {
  int vmax = ModelParams{}.vmax;
  int trot = ModelParams{}.trot;
  std::string follower = to_string(ModelParams{}.follower);
  ModelParams to_params() const;
};
// Each agent's task over time for the viewer page, from the lifelong
// validator's replay of a result (mawpf view --tasks, LifelongResult.write_viewer).
LifelongView lifelong_view(int agents, const std::vector<int>& task_cells, const LifelongReport& report);
// --seed and the model flags (--vmax, --trot, --follower) of the commands
// that build an instance from a scenario (solve, lifelong), strict parsers.
void add_instance_flags(CLI::App& app, std::uint64_t& seed, ModelFlags& model);
// -N: the largest agent count a result file may hold (result_io's bound).
constexpr int kMaxAgents = 1 << 24;

}  // namespace mawpf::cli
