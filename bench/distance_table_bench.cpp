// Google Benchmark: building one agent's distance table (the full backward
// BFS) and answering one lazy query, on two shared maps at Vmax=2, Trot=2.
// Counters: states in the table and bytes per table.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/io/scenario.hpp"

namespace {

std::string maps_dir() {
  const char* env = std::getenv("MAWPF_MAPS");
  return env ? env : "../shared/maps";
}

struct Fixture {
  std::shared_ptr<const mawpf::Grid> grid;
  mawpf::Instance instance;
};

const Fixture& fixture(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto& f = cache[name];
  if (!f) {
    auto grid = std::make_shared<const mawpf::Grid>(mawpf::load_map(maps_dir() + "/" + name + ".map"));
    f = std::make_unique<Fixture>(Fixture{grid, mawpf::generate_instance(grid, 64, mawpf::ModelParams{}, 1)});
  }
  return *f;
}

void BM_FullTable(benchmark::State& state, const std::string& map) {
  const Fixture& f = fixture(map);
  std::size_t bytes = 0, i = 0;
  for (auto _ : state) {
    mawpf::DistanceTable table(*f.instance.model, f.instance.goals[i++ % 64]);
    table.complete();
    bytes = table.bytes();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["states"] = static_cast<double>(f.instance.model->num_states());
  state.counters["bytes_per_table"] = static_cast<double>(bytes);
}

void BM_LazyStartQuery(benchmark::State& state, const std::string& map) {
  const Fixture& f = fixture(map);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t agent = i++ % 64;
    mawpf::DistanceTable table(*f.instance.model, f.instance.goals[agent]);
    benchmark::DoNotOptimize(table.get(f.instance.starts[agent]));
  }
}

BENCHMARK_CAPTURE(BM_FullTable, random_64_64_20, std::string("random-64-64-20"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullTable, warehouse_20_40_10_2_2, std::string("warehouse-20-40-10-2-2"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LazyStartQuery, random_64_64_20, std::string("random-64-64-20"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LazyStartQuery, warehouse_20_40_10_2_2, std::string("warehouse-20-40-10-2-2"))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
