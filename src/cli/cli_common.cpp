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
