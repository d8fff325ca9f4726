#pragma once
// Exact single-agent distances to a goal state in the MAWPF state graph, by a
// backward breadth-first search over reversed transitions (SPEC 5). The search
// is lazy: it runs only as far as the queried states need, and resumes later.
//
// Memory: one byte per state of the dense state index (passable cells x
// states per cell) and two per cell (LabelStore; address space, pages become
// resident as the search reaches them), plus the BFS frontier, which is
// released when the search completes. 1000 agents on warehouse-20-40-10-2-2
// (620,096 states at Vmax=2, Trot=2) cost 1000 x 0.70 MB = 0.70 GB (2 bytes
// per state, 1.24 MB per agent, until the fifteenth session).
// Capped tables (exact_radius R > 0, the scalable heuristic) keep labels only
// for the cells within R Vmax moves of the goal (a diamond of 2 r^2 + 2 r + 1
// cells, r = R Vmax) plus a bit over one byte of cell distance per passable
// cell (CellDistances).
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "mawpf/util/deadline.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/model/motion_model.hpp"
#include "mawpf/search/cell_distances.hpp"
#include "mawpf/search/guided_frontier.hpp"
#include "mawpf/search/label_store.hpp"

namespace mawpf {

class KinematicBound;

class DistanceTable {
 public:
  static constexpr std::uint16_t kUnreachable = 0xFFFF;

  // `model` is not owned and must outlive the table. With `exact_radius`
  // R > 0 the table is capped as for AtRestIn below (exact up to R steps,
  // estimates beyond): the scalable heuristic of large fleets.
  // With a `focus_cell` (>= 0: the agent's start cell) an exact table's
  // search is guided towards it (GuidedFrontier, A*): the same distances,
  // found nearest the start-goal corridor first. Capped tables ignore it.
  DistanceTable(const MotionModel& model, const AgentState& goal, int exact_radius = 0, int focus_cell = -1);
  // Distances to a goal *cell* (lifelong tasks, SPEC 8): every state of the
  // cell at rest, any heading, is a goal (a multi-source backward search).
  // With `exact_radius` R > 0 the search stops after the states at distance
  // R: those distances are exact, every farther state gets an estimate above
  // R that grows with its 4-connected cell distance to the goal (estimate()),
  // for about 8% of the state search at R = 32 on warehouse-20-40-10-2-2
  // (docs/decisions.md, Lifelong). The estimate is in its own unit (a third
  // of a cell): it only orders the candidates of an agent far from its goal.
  struct AtRestIn {
    int cell;
    int exact_radius = 0;  // 0: exact everywhere
  };
  DistanceTable(const MotionModel& model, AtRestIn goal);
  // Restarts the table for a new goal cell, reusing its memory (no new pages).
  void reset(AtRestIn goal);

  // Steps from `s` to the goal state; kUnreachable when there is no path.
  // Beyond a capped table's radius the value is an estimate, not a bound.
  std::uint16_t get(const AgentState& s);
  std::uint16_t get_index(std::uint32_t state_index);
  // As get(), but gives up once `deadline` has passed (checked every
  // kDeadlineStride expansions, about a millisecond of search): nullopt then,
  // and the search resumes where it stopped on the next call.
  std::optional<std::uint16_t> get_within(const AgentState& s, const Deadline& deadline);
  static constexpr int kDeadlineStride = 4096;
  // Runs the backward search until every state within `distance` steps of
  // the goal is labelled (or the table is complete or capped), giving up once
  // `deadline` has passed; true when done. A guided table labels every state
  // within `distance` steps on a path from the focus cell (f <= distance).
  bool label_within(int distance, const Deadline& deadline);
  // Runs the backward search to the end.
  void complete();
  // As complete(), but gives up once `deadline` has passed (checked every
  // kDeadlineStride expansions); true when complete.
  bool complete_within(const Deadline& deadline);
  // No state left to expand: searched to the end, or to the exact radius.
  bool is_complete() const { return guided_ ? guide_.empty() : frontier_.empty(); }
  bool is_guided() const { return guided_; }  // guided and not complete yet
  // True when some distances are estimates (exact_radius reached).
  bool is_capped() const { return capped_; }
  // No exact radius: every distance it gives is exact, so one step changes
  // it by at most 1 (PIBT's best-first candidates rely on that).
  bool exact_everywhere() const { return radius_ == 0; }
  // Beyond the exact radius, `bound(s, cell distance, goal)` (at least R + 1)
  // instead of PIBT's estimate: an admissible lower bound, for A* (not
  // owned; tables of a goal state only, as the bound needs the goal heading).
  // The estimate keeps an agent's candidates in a strict order but is not a
  // bound (3 units per cell where a cell may cost half a step).
  void set_far_bound(const KinematicBound* bound) { far_bound_ = bound; }
  // PIBT's estimate beyond the exact radius follows keep-right lanes: it
  // grows with the cell distance in which moves against a lane and lane
  // changes cost extra (CellDistances with lanes, computed when the search
  // caps). Not owned; for kOrder estimates only (not a bound). Call before
  // the search reaches the radius (right after construction or reset).
  void set_lanes(const LaneGuidance* lanes, LaneCosts costs) {
    lanes_ = costs.any() ? lanes : nullptr;
    lane_costs_ = costs;
  }
  // True when `s`'s distance is known exactly already (labelled by the search).
  bool labelled(const AgentState& s) const;
  // 4-connected cell distances to the goal cell per passable index, kept by
  // capped tables only (empty otherwise).
  const CellDistances& cell_distances() const { return cell_dist_; }
  long long expansions() const { return expansions_; }  // states expanded so far
  std::size_t bytes() const;
  const AgentState& goal() const { return goal_; }

 private:
  void allocate(int exact_radius);
  void place_window(int goal_cell);
  // The label slot of a dense state index; LabelStore::kNone outside a capped table's window.
  std::size_t slot(std::uint32_t index) const;
  void start(AtRestIn goal);  // seeds the search; labels must be zero
  // Clears the frontier, places the window and, when capped, computes the
  // cell distances; the radius is allocate()'s.
  void start_search(int goal_cell);
  void expand_one();
  void expand_guided();
  // The state's distance is final (breadth-first: labelled; guided: closed).
  bool known(std::uint32_t index) const;
  template <class More>
  bool expand_within(More more, const Deadline& deadline);
  void cap();
  std::uint16_t estimate(std::uint32_t index) const;
  // estimate() of a state whose passable cell index `passable` has cell distance `cells`.
  std::uint16_t estimate_at(std::uint32_t index, std::uint32_t passable, int cells) const;

  const MotionModel* model_;
  AgentState goal_;
  // Label per state: distance + 1, 0 = not reached yet. Zero means "not
  // reached" so that the table comes from calloc: fresh zero pages that are
  // touched only as the search reaches them, instead of a memset of the
  // whole table before the first deadline check (14 MB per agent on a
  // 1024 x 1024 map). One byte per state (LabelStore).
  LabelStore labels_;
  std::size_t size_ = 0;
  // Capped tables: the cells whose states have labels, a diamond around the
  // goal (Manhattan distance at most reach = R * Vmax: R steps of at most
  // Vmax cells), row by row; row_begin[k] is the first cell of row k = dy + reach.
  struct Window {
    int cx = 0, cy = 0, reach = 0;
    std::vector<std::uint32_t> row_begin;
  };
  Window window_;
  bool windowed_ = false;  // labels only for the window's cells (else dense)
  // A deque frees its blocks as they drain, so the queue stays the size of
  // the BFS frontier, not of the table (a vector with a head index measured
  // no faster under callgrind).
  std::deque<std::uint32_t> frontier_;
  // Guided (exact tables with a focus): the open list instead of frontier_.
  bool guided_ = false;
  GuidedFrontier guide_;
  long long expansions_ = 0;
  // Exact radius (0: none), and for the estimate beyond it: cell distances
  // to the goal cell per passable index, and the least of them at distance R.
  int radius_ = 0;
  bool capped_ = false;
  int far_offset_ = 0;
  CellDistances cell_dist_;
  const KinematicBound* far_bound_ = nullptr;
  // With lanes: the lane-weighted cell distances the estimate grows with
  // (cell_dist_ stays the 4-connected distance: the window, the exact c*_i
  // search's bound and far_bound_ need it).
  const LaneGuidance* lanes_ = nullptr;
  LaneCosts lane_costs_;
  CellDistances lane_dist_;
  // The cell distances the estimate grows with.
  const CellDistances& far_cells() const { return lanes_ ? lane_dist_ : cell_dist_; }
};

// The exact radius a run uses: `requested` when >= 0; else (auto) 0 (exact
// tables) unless agents x states of the state graph exceed `auto_work`, then
// `auto_radius`.
int resolve_exact_radius(int requested, const MotionModel& model, int agents, std::size_t auto_work,
                         int auto_radius);

// c*_i of every agent, computed one table at a time per thread and dropped
// right after (at most `threads` tables alive): for callers that need the
// distances but not the tables (scenario generation, the result's soc_lb).
std::vector<int> start_distances_low_memory(const Instance& instance, int threads);

// What a capped table answers beyond its exact radius.
enum class FarEstimate {
  kOrder,       // PIBT's estimate: candidates in a strict order
  kLowerBound,  // KinematicBound: admissible, for A*
};

// One lazily created table per agent of an instance.
class DistanceTables {
 public:
  // `exact_radius` as for DistanceTable (0: exact tables).
  // `guided`: exact tables search towards the agent's start (DistanceTable's
  // focus), same distances (TableParams::guided_tables).
  explicit DistanceTables(const Instance& instance, int exact_radius = 0,
                          FarEstimate far = FarEstimate::kOrder, bool guided = true);
  int exact_radius() const { return radius_; }
  DistanceTable& agent(int i);
  // Makes agent i use `table` (shared, e.g. one table per lifelong task cell)
  // instead of the one for its instance goal.
  void bind(int i, std::shared_ptr<DistanceTable> table) { tables_[i] = std::move(table); }
  // Where agent(i) takes a table it does not have yet: `provider(i)` when set
  // (a table built elsewhere, e.g. on another thread), else, or when that
  // returns null, a new one of its own.
  // With `ready`, the provider is asked only once ready(i) says it has agent
  // i's table (no wait); until then agent(i) is a table of its own (e.g.
  // capped, with a lower bound beyond), replaced by the provider's as soon as
  // it is ready. References from agent(i) are then valid until the next call.
  using Provider = std::function<std::shared_ptr<DistanceTable>(int)>;
  using ReadyProbe = std::function<bool(int)>;
  void set_provider(Provider provider, ReadyProbe ready = {});
  // Tables created from now on follow `lanes` beyond their exact radius
  // (DistanceTable::set_lanes; kOrder estimates only; zero costs: off).
  void set_lanes(std::shared_ptr<const LaneGuidance> lanes, LaneCosts costs) {
    lanes_ = std::move(lanes);
    lane_costs_ = costs;
  }
  std::uint16_t get(int i, const AgentState& s) { return agent(i).get(s); }
  // c*_i for every agent (from its start); kUnreachable entries mean no path.
  std::vector<int> start_distances();
  long long lower_bound();  // LB = sum of c*_i
  // Creates every agent's table and runs each search until its start state is
  // labelled, and on until every state within c*_i + `margin` steps of the
  // goal is (the search reads those next, see TableParams::warm_up_margin),
  // on `threads` threads (tables are independent, so this is the one
  // place where they are built concurrently). Tables are created by the
  // workers, one at a time, and each search checks the deadline as it runs,
  // so this returns within about a millisecond of the deadline; tables not
  // reached stay absent (created lazily by agent()). An exception in a worker
  // (std::bad_alloc) is rethrown here. `on_table` runs (on the worker's
  // thread) after each table: a progress hook.
  void warm_up(int threads, const Deadline& deadline, const std::function<void()>& on_table = {},
               int margin = 0);
  // Runs every table's search to the end on `threads` threads (after
  // warm_up); true when all are complete: from then on get() only reads, so
  // several threads may share the tables. False when the deadline passed first.
  bool complete_all(int threads, const Deadline& deadline);
  long long expansions() const;  // states expanded by all tables so far
  std::size_t bytes() const;

 private:
  std::shared_ptr<DistanceTable> make(int i) const;

  const Instance* instance_;
  int radius_ = 0;
  bool guided_ = true;
  std::shared_ptr<const KinematicBound> far_bound_;  // FarEstimate::kLowerBound
  std::shared_ptr<const LaneGuidance> lanes_;        // set_lanes
  LaneCosts lane_costs_;
  std::vector<std::shared_ptr<DistanceTable>> tables_;
  Provider provider_;
  ReadyProbe ready_;
  std::vector<char> own_;  // with ready_: tables_[i] is its own, not the provider's
};

}  // namespace mawpf
