#include "mawpf/solvers/solver_params.hpp"

#include <algorithm>
#include <initializer_list>

namespace mawpf {
namespace {

// The enumerator among `all` whose to_string() is `name`.
template <class Enum>
std::optional<Enum> parse_by_name(std::string_view name, std::initializer_list<Enum> all) {
  for (const Enum e : all) {
    if (name == to_string(e)) return e;
  }
  return std::nullopt;
}

}  // namespace

std::string to_string(PibtVariant variant) {
  return variant == PibtVariant::kClassic ? "classic" : "multistep";
}

std::optional<PibtVariant> parse_pibt_variant(std::string_view name) {
  if (name == "multistep") return PibtVariant::kMultiStep;
  if (name == "classic") return PibtVariant::kClassic;
  return std::nullopt;
}

int resolved_commit_steps(int commit_steps, double corridor_share, int horizon, int vmax) {
  if (commit_steps > 0) return commit_steps;
  if (corridor_share > LacamParams::kCorridorShare) return 1;
  return std::clamp(horizon - vmax - 1, 1, 2);
}

int resolved_far_commit_steps(const LacamParams& params, int agents, double corridor_share, int horizon,
                              int vmax, int near_commit_steps) {
  if (params.far_commit_steps >= 0) return params.far_commit_steps;
  if (agents < params.far_commit_min_agents || corridor_share > LacamParams::kCorridorShare) return 0;
  return std::max(horizon - vmax, near_commit_steps);
}

PibtParams push_limit_for(PibtParams params, bool lacam) {
  if (params.push_limit < 0) params.push_limit = lacam ? 2 : 0;
  return params;
}

std::string to_string(Lns2Neighborhood neighborhood) {
  switch (neighborhood) {
    case Lns2Neighborhood::kAdaptive: return "adaptive";
    case Lns2Neighborhood::kCollision: return "collision";
    case Lns2Neighborhood::kRandomWalk: return "randomwalk";
    case Lns2Neighborhood::kRandom: return "random";
  }
  return "adaptive";
}

std::optional<Lns2Neighborhood> parse_lns2_neighborhood(std::string_view name) {
  return parse_by_name(name, {Lns2Neighborhood::kAdaptive, Lns2Neighborhood::kCollision,
                              Lns2Neighborhood::kRandomWalk, Lns2Neighborhood::kRandom});
}

std::string to_string(AnytimeMode mode) {
  switch (mode) {
    case AnytimeMode::kStar: return "star";
    case AnytimeMode::kRefine: return "refine";
    case AnytimeMode::kBoth: return "both";
  }
  return "both";
}

std::optional<AnytimeMode> parse_anytime_mode(std::string_view name) {
  return parse_by_name(name, {AnytimeMode::kStar, AnytimeMode::kRefine, AnytimeMode::kBoth});
}

std::string to_string(LaneMode mode) {
  switch (mode) {
    case LaneMode::kAuto: return "auto";
    case LaneMode::kOn: return "on";
    case LaneMode::kOff: return "off";
  }
  return "auto";
}

std::optional<LaneMode> parse_lane_mode(std::string_view name) {
  return parse_by_name(name, {LaneMode::kAuto, LaneMode::kOn, LaneMode::kOff});
}

}  // namespace mawpf
