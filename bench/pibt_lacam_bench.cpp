// Google Benchmark for PIBT/LaCAM for MAWPF (Vmax=2, Trot=2, forbid):
//  - CandidateEnumeration: candidate horizon paths of 512 start states
//    (fresh cache each iteration), with and without pruning.
//  - GeneratorCall: one PIBT-for-MAWPF call from a configuration reached
//    after 40 rolling-horizon steps (warm caches), 200 agents on
//    random-64-64-20 and 2,000 on warehouse-20-40-10-2-2.
//  - LacamSolve: a whole LaCAM run, 200 agents on random-64-64-20, its plan
//    checked by the validator (untimed).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "solvers/pibt/horizon_paths.hpp"
#include "mawpf/solvers/lacam.hpp"
#include "solvers/pibt/pibt_generator.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/validate/validator.hpp"

namespace {

std::string maps_dir() {
  const char* env = std::getenv("MAWPF_MAPS");
  return env ? env : "../shared/maps";
}

std::shared_ptr<const mawpf::Grid> map(const std::string& name) {
  return std::make_shared<const mawpf::Grid>(mawpf::load_map(maps_dir() + "/" + name + ".map"));
}

void BM_CandidateEnumeration(benchmark::State& state) {
  const auto grid = map("random-64-64-20");
  const mawpf::MotionModel model(*grid, mawpf::ModelParams{});
  const bool prune = state.range(1) != 0;
  std::size_t candidates = 0;
  for (auto _ : state) {
    mawpf::HorizonPaths paths(model, static_cast<int>(state.range(0)), prune);
    candidates = 0;
    for (std::uint32_t k = 0; k < 512; ++k) candidates += paths.get(model.state_at(k * 97 % model.num_states())).size();
    benchmark::DoNotOptimize(candidates);
  }
  state.counters["candidates_per_state"] = static_cast<double>(candidates) / 512;
  state.SetItemsProcessed(state.iterations() * 512);
}
BENCHMARK(BM_CandidateEnumeration)->Args({6, 1})->Args({6, 0})->Args({4, 1})->Unit(benchmark::kMillisecond);

// Times generator calls of a generator with `timed` from the configuration
// that a generator with `drawn` reaches after `steps` rolling-horizon steps
// (warm caches): the benchmarks below draw with the feature they vary off, so
// that every variant and binary times the same configuration.
void time_generator_calls(benchmark::State& state, const mawpf::Instance& instance, mawpf::DistanceTables& dist,
                          const mawpf::PibtParams& drawn, const mawpf::PibtParams& timed, int steps) {
  mawpf::pibt::Generator warmup(instance, dist, drawn, 1);
  std::vector<float> priorities = mawpf::pibt::initial_priorities(instance, dist);
  mawpf::Config q = instance.starts;
  std::vector<mawpf::Config> out;
  const mawpf::Deadline forever;
  for (int step = 0; step < steps; ++step) {
    if (!warmup.generate(q, mawpf::pibt::priority_order(priorities), {}, out, forever)) break;
    q = out[0];
    mawpf::pibt::update_priorities(q, instance.goals, priorities);
  }
  mawpf::pibt::Generator generator(instance, dist, timed, 1);
  const std::vector<int> order = mawpf::pibt::priority_order(priorities);
  for (auto _ : state) benchmark::DoNotOptimize(generator.generate(q, order, {}, out, forever));
  state.counters["pibt_calls"] = benchmark::Counter(static_cast<double>(generator.stats().pibt_calls),
                                                    benchmark::Counter::kAvgIterations);
}

// One generator call from the configuration after 40 steps (drawn with
// free_pass_after = 0), by a generator with free_pass_after = state.range(0).
void BM_GeneratorCall(benchmark::State& state, const std::string& map_name, int agents, int exact_radius) {
  const mawpf::Instance instance = mawpf::generate_instance(map(map_name), agents, mawpf::ModelParams{}, 1);
  mawpf::DistanceTables dist(instance, exact_radius);
  mawpf::PibtParams drawn;
  drawn.free_pass_after = 0;
  mawpf::PibtParams timed;
  timed.free_pass_after = static_cast<int>(state.range(0));
  time_generator_calls(state, instance, dist, drawn, timed, 40);
}
// 200 agents with exact tables; 2,000 on the warehouse with capped ones (R = 16,
// the auto rule's choice there), in the dense first steps of issue 12's target.
// Argument: free_pass_after (0: off, the candidates are tried one by one).
BENCHMARK_CAPTURE(BM_GeneratorCall, random_64_64_20_200, std::string("random-64-64-20"), 200, 0)
    ->Arg(0)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GeneratorCall, warehouse_20_40_2000_r16, std::string("warehouse-20-40-10-2-2"), 2000, 16)
    ->Arg(0)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

// One generator call as LaCAM makes it (push limit state.range(0), 2 under
// LaCAM), from the configuration after `steps` steps drawn without a push
// limit: the dense crowds of issue 12 (2,000 and 10,000 agents on the
// warehouse, capped tables as the auto rule picks there).
void BM_GeneratorCallPushLimit(benchmark::State& state, const std::string& map_name, int agents, int steps) {
  const mawpf::Instance instance = mawpf::generate_instance(map(map_name), agents, mawpf::ModelParams{}, 1);
  mawpf::DistanceTables dist(instance, 16);
  dist.warm_up(2, mawpf::Deadline());
  mawpf::PibtParams drawn;
  drawn.push_limit = 0;
  mawpf::PibtParams timed;
  timed.push_limit = static_cast<int>(state.range(0));
  time_generator_calls(state, instance, dist, drawn, timed, steps);
}
BENCHMARK_CAPTURE(BM_GeneratorCallPushLimit, warehouse_20_40_2000, std::string("warehouse-20-40-10-2-2"), 2000, 40)
    ->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GeneratorCallPushLimit, warehouse_20_40_10000, std::string("warehouse-20-40-10-2-2"), 10000, 10)
    ->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_LacamSolve(benchmark::State& state) {
  const mawpf::Instance instance =
      mawpf::generate_instance(map("random-64-64-20"), 200, mawpf::ModelParams{}, state.range(0));
  for (auto _ : state) {
    mawpf::SolveOptions options;
    options.seed = static_cast<std::uint64_t>(state.range(0));
    options.deadline = mawpf::Deadline(30000);
    const mawpf::Result r = mawpf::lacam::solve(instance, options);
    // The validator is the oracle of every plan, outside the timed part.
    state.PauseTiming();
    if (r.status != mawpf::SolveStatus::kSolved) {
      state.SkipWithError("not solved");
    } else if (const auto report = mawpf::validate_plan(instance, r.plan); !report.valid()) {
      state.SkipWithError(("invalid plan: " + report.violation->message).c_str());
    } else {
      state.counters["soc"] = static_cast<double>(report.soc);
    }
    state.ResumeTiming();
  }
}
BENCHMARK(BM_LacamSolve)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
