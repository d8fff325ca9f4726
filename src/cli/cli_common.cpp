#include "cli/cli_common.hpp"

#include "cli/cli_internal.hpp"
#include "cli/cli_numbers.hpp"
#include "mawpf/util/error.hpp"

namespace mawpf::cli {

void add_file_flags(CLI::App& app, FileFlags& flags) {
  app.add_option("--max-input-mb", flags.max_input_mb, "largest input file read, in MB")
      ->capture_default_str()
      ->transform(strict_int(1, 1 << 20));
}

std::shared_ptr<const Grid> load_shared_map(const std::string& path, const FileFlags& files) {
  return std::make_shared<const Grid>(parse_map(read_input_file(path, files.max_bytes()), path));
}

Scenario load_scenario_file(const std::string& path, const FileFlags& files) {
  return parse_scenario(read_input_file(path, files.max_bytes()), path);
}

TaskList load_tasks_file(const std::string& path, const Grid& grid, const FileFlags& files) {
  return parse_tasks(read_input_file(path, files.max_bytes()), path, grid);
}

ResultFile load_result_file(const std::string& path, const Grid& grid, const FileFlags& files) {
  return parse_result(read_input_file(path, files.max_bytes()), path, grid);
}

void write_text_file(const std::string& path, const std::string& text, const std::vector<std::string>& inputs) {
  refuse_output_over_input(path, inputs);
  write_file_atomic(path, text);
}

LifelongView lifelong_view(int agents, const std::vector<int>& task_cells, const LifelongReport& report) {
  LifelongView view;
  const auto n = static_cast<std::size_t>(agents);
  for (std::size_t i = 0; i < n; ++i) view.first_task_cell.push_back(i < task_cells.size() ? task_cells[i] : -1);
  for (std::size_t k = 0; k < report.finish_times.size(); ++k) {
    const int next = report.next_tasks[k];
    view.finishes.push_back({report.finish_times[k], report.finish_agents[k], next < 0 ? -1 : task_cells[next]});
  }
  return view;
}

void add_instance_flags(CLI::App& app, std::uint64_t& seed, ModelFlags& model) {
  app.add_option("--seed", seed, "random seed (also assigns headings of 9-field scenario lines)")
      ->capture_default_str()
      ->transform(strict_seed());
  app.add_option("--vmax", model.vmax, "maximum speed (cells per step)")
      ->capture_default_str()
      ->transform(strict_int(1, ModelParams::kMaxVmax));
  app.add_option("--trot", model.trot, "steps per 90-degree rotation")
      ->capture_default_str()
      ->transform(strict_int(1, ModelParams::kMaxTrot));
  app.add_option("--follower", model.follower, "follower collisions: forbid | allow")
      ->capture_default_str()
      ->check(CLI::IsMember({"forbid", "allow"}));
}

ModelParams ModelFlags::to_params() const {
  if (vmax < 1 || vmax > ModelParams::kMaxVmax) {
    throw UsageError("--vmax must be in [1, " + std::to_string(ModelParams::kMaxVmax) + "]");
  }
  if (trot < 1 || trot > ModelParams::kMaxTrot) {
    throw UsageError("--trot must be in [1, " + std::to_string(ModelParams::kMaxTrot) + "]");
  }
  ModelParams params;
  params.vmax = vmax;
  params.trot = trot;
  params.follower = follower == "allow" ? FollowerMode::kAllow : FollowerMode::kForbid;
  return params;
}

}  // namespace mawpf::cli
