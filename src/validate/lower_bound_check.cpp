// The validator's recomputation of soc_lb (`mawpf validate --check-lb`).
#include <numeric>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf {

std::optional<Violation> check_lower_bound(const Instance& instance, const ResultFile& result, int threads) {
  const std::vector<int> distances = start_distances_low_memory(instance, threads);
  const long long exact = std::accumulate(distances.begin(), distances.end(), 0LL);
  const auto marker = result.keys.find("soc_lb_exact");
  const bool claims_exact = marker == result.keys.end() || marker->second != "0";
  if (claims_exact ? result.soc_lb == exact : result.soc_lb <= exact) return std::nullopt;
  Violation v;
  v.rule = "wrong-soc-lb";
  v.message = "result: wrong soc lb (soc_lb=" + std::to_string(result.soc_lb) + " but the instance's LB (sum of c*_i) is " +
              std::to_string(exact) + (claims_exact ? ")" : "; soc_lb_exact=0 allows a smaller value, not a larger)");
  return v;
}

}  // namespace mawpf
