// The refiner's adaptive choice of neighbourhood size, and its statistics.
#include <algorithm>
#include <cstdio>
#include <string>

#include "solvers/lacam/refiner.hpp"

namespace mawpf::lacam {

std::string Refiner::weights() const {
  std::string out = selector_.describe();
  if (size_gain_.size() == 1) return out;
  for (std::size_t k = 0; k < size_gain_.size(); ++k) {
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, ",size%d:%.3f", base_size_ << k, size_rate(k));
    out += buffer;
  }
  return out;
}

std::string Refiner::kind_stats() const {
  std::string out;
  for (std::size_t k = 0; k < kind_counts_.size(); ++k) {
    const KindCounts& c = kind_counts_[k];
    if (c.iterations == 0) continue;
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%s%s:%lld/%lld/%lld", out.empty() ? "" : ",",
                  to_string(static_cast<NeighborhoodKind>(k)).c_str(), c.iterations, c.improvements,
                  c.gained);
    out += buffer;
  }
  if (blockers_fallbacks_ > 0) out += ",blockers_fallbacks:" + std::to_string(blockers_fallbacks_);
  return out;
}

// SoC gained per 1,000 expansions with size level k, from its decayed sums.
double Refiner::size_rate(std::size_t k) const { return 1000.0 * size_gain_[k] / size_work_[k]; }

// Roulette over the size levels by their gain rates, each level kept at a
// tenth of the best rate at least (no draw with one level: the fixed-size
// runs keep their random sequence).
int Refiner::choose_size_level() {
  if (size_gain_.size() == 1) return 0;
  double best = 0;
  for (std::size_t k = 0; k < size_gain_.size(); ++k) best = std::max(best, size_rate(k));
  std::vector<double> w;
  double sum = 0;
  for (std::size_t k = 0; k < size_gain_.size(); ++k) {
    w.push_back(std::max(size_rate(k), 0.1 * best) + 1e-12);
    sum += w.back();
  }
  double r = uniform01(rng_) * sum;
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    if (r < w[k]) return static_cast<int>(k);
    r -= w[k];
  }
  return static_cast<int>(w.size()) - 1;
}

// The gain per expansion (deterministic, unlike time, and what an iteration
// costs) as a ratio of exponentially decayed sums: gains are rare (one
// iteration in 20 late on), so a per-iteration weight update as LNS2's
// decays every size to its floor between two gains.
void Refiner::update_size_weight(long long gain, std::int64_t expansions) {
  if (size_gain_.size() == 1) return;
  constexpr double kKeep = 0.995;  // per iteration of the same level
  size_gain_[size_level_] =
      kKeep * size_gain_[size_level_] + static_cast<double>(std::max(0LL, gain));
  size_work_[size_level_] =
      kKeep * size_work_[size_level_] + static_cast<double>(std::max<std::int64_t>(expansions, 1));
}

}  // namespace mawpf::lacam
