#pragma once
// Helpers shared by the CLI subcommands.
#include <memory>
#include <string>

#include "mawpf/model/grid.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf::cli {

std::shared_ptr<const Grid> load_shared_map(const std::string& path);
// Writes text to `path` (InputError when it cannot be written).
void write_text_file(const std::string& path, const std::string& text);
// Model flags with range checks (UsageError).
struct ModelFlags {
  int vmax = ModelParams{}.vmax;
  int trot = ModelParams{}.trot;
  std::string follower = to_string(ModelParams{}.follower);
  ModelParams to_params() const;
};

}  // namespace mawpf::cli
