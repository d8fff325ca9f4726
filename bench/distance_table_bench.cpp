// Google Benchmark: building one agent's distance table (the full backward
// BFS) and answering one lazy query, on two shared maps at Vmax=2, Trot=2.
// Counters: states in the table and bytes per table.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mawpf/search/cell_distances.hpp"
#include "mawpf/search/lane_guidance.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/solver_params.hpp"

namespace {

std::string maps_dir() {
  const char* env = std::getenv("MAWPF_MAPS");
  return env ? env : "../shared/maps";
}

struct Fixture {
  std::shared_ptr<const mawpf::Grid> grid;
  mawpf::Instance instance;
};

// A 1000 x 1000 map, 20% blocked (scripts/make_large_map.py's kind), built in
// memory: large maps are never stored in the repository.
mawpf::Grid large_random_map() {
  std::mt19937_64 rng(1);
  std::bernoulli_distribution blocked(0.2);
  std::string text = "type octile\nheight 1000\nwidth 1000\nmap\n";
  for (int y = 0; y < 1000; ++y) {
    for (int x = 0; x < 1000; ++x) text += blocked(rng) ? '@' : '.';
    text += '\n';
  }
  return mawpf::parse_map(text, "random-1000-1000-20");
}

const Fixture& fixture(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto& f = cache[name];
  if (!f) {
    auto grid = std::make_shared<const mawpf::Grid>(name == "random-1000-1000-20"
                                                        ? large_random_map()
                                                        : mawpf::load_map(maps_dir() + "/" + name + ".map"));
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

// One table as the solvers' warm-up builds it: up to the start, then every
// state within c*_i + 8 (TableParams::warm_up_margin), breadth-first or
// guided towards the start (TableParams::guided_tables).
void BM_WarmUpTable(benchmark::State& state, const std::string& map, bool guided) {
  const Fixture& f = fixture(map);
  std::size_t i = 0;
  long long expansions = 0, tables = 0;
  for (auto _ : state) {
    const std::size_t agent = i++ % 64;
    const int focus = guided ? f.instance.starts[agent].cell : -1;
    mawpf::DistanceTable table(*f.instance.model, f.instance.goals[agent], 0, focus);
    const int start = table.get(f.instance.starts[agent]);
    table.label_within(start + 8, mawpf::Deadline(60'000));
    expansions += table.expansions();
    ++tables;
  }
  state.counters["expansions"] = static_cast<double>(expansions) / static_cast<double>(std::max(tables, 1LL));
}

// The far-field part of a capped table: one cell BFS (CellDistances).
void BM_CellDistances(benchmark::State& state, const std::string& map) {
  const Fixture& f = fixture(map);
  mawpf::CellDistances cells;
  std::size_t i = 0;
  for (auto _ : state) {
    cells.compute(*f.instance.model, f.instance.goals[i++ % 64].cell);
    benchmark::DoNotOptimize(cells[0]);
  }
  state.counters["cells"] = static_cast<double>(cells.size());
  state.counters["bytes_per_table"] = static_cast<double>(cells.bytes());
}

// The same with keep-right lanes at the default costs: the far field of
// capped tables with lane guidance.
void BM_CellDistancesLanes(benchmark::State& state, const std::string& map) {
  const Fixture& f = fixture(map);
  const mawpf::LaneGuidance lanes(*f.instance.model);
  mawpf::CellDistances cells;
  std::size_t i = 0;
  for (auto _ : state) {
    cells.compute(*f.instance.model, f.instance.goals[i++ % 64].cell, &lanes,
                  mawpf::LaneCosts{mawpf::TableParams{}.lane_penalty, mawpf::TableParams{}.lane_change_penalty});
    benchmark::DoNotOptimize(cells[0]);
  }
  state.counters["lane_cells"] = static_cast<double>(lanes.lane_cells());
}

// One capped table as a large fleet's warm-up builds it (R = 16, keep-right
// lanes at the default costs, c*_i + 8): both cell searches, the states
// within R, the cap. The tables are kept until the end of the run, as a
// solve keeps them, so their pages are fresh ones (up to 2,000 at a time).
void BM_CappedTable(benchmark::State& state, const std::string& map) {
  const Fixture& f = fixture(map);
  const mawpf::LaneGuidance lanes(*f.instance.model);
  const mawpf::TableParams params;
  std::vector<std::unique_ptr<mawpf::DistanceTable>> kept;
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const std::size_t agent = i++ % 64;
    auto table = std::make_unique<mawpf::DistanceTable>(*f.instance.model, f.instance.goals[agent], params.auto_radius);
    table->set_lanes(&lanes, mawpf::LaneCosts{params.lane_penalty, params.lane_change_penalty});
    const int start = table->get(f.instance.starts[agent]);
    table->label_within(start + params.warm_up_margin, mawpf::Deadline(60'000));
    bytes = table->bytes();
    kept.push_back(std::move(table));
    if (kept.size() == 2000) {
      state.PauseTiming();
      kept.clear();
      state.ResumeTiming();
    }
  }
  state.counters["bytes_per_table"] = static_cast<double>(bytes);
}

BENCHMARK_CAPTURE(BM_CappedTable, warehouse_20_40_10_2_2, std::string("warehouse-20-40-10-2-2"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CellDistances, warehouse_20_40_10_2_2, std::string("warehouse-20-40-10-2-2"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CellDistancesLanes, warehouse_20_40_10_2_2, std::string("warehouse-20-40-10-2-2"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CellDistances, random_1000_1000_20, std::string("random-1000-1000-20"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullTable, random_64_64_20, std::string("random-64-64-20"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullTable, warehouse_20_40_10_2_2, std::string("warehouse-20-40-10-2-2"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WarmUpTable, random_64_64_20_bfs, std::string("random-64-64-20"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WarmUpTable, random_64_64_20_guided, std::string("random-64-64-20"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WarmUpTable, warehouse_20_40_10_2_2_bfs, std::string("warehouse-20-40-10-2-2"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WarmUpTable, warehouse_20_40_10_2_2_guided, std::string("warehouse-20-40-10-2-2"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LazyStartQuery, random_64_64_20, std::string("random-64-64-20"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LazyStartQuery, warehouse_20_40_10_2_2, std::string("warehouse-20-40-10-2-2"))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
