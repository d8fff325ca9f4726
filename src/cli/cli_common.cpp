#include "cli/cli_common.hpp"

#include <fstream>

#include "cli/cli_internal.hpp"
#include "mawpf/util/error.hpp"

namespace mawpf::cli {

std::shared_ptr<const Grid> load_shared_map(const std::string& path) {
  return std::make_shared<const Grid>(load_map(path));
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "cannot open for writing");
  out << text;
  out.flush();
  if (!out) throw InputError(path, 0, "write failed");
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
