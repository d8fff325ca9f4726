#pragma once
// Time-indexed reservation of the cells that planned agents use (SPEC 4), for
// prioritized planning and other solvers that plan one agent against others.
//
// Step t is the transition Q_t -> Q_{t+1}. For every reserved step the table
// records, per cell, which agents claim it and which depart from it, as the
// model's CollisionRule says (model/step_footprint.hpp); queries ask the same
// rule, so the table holds no collision rule of its own. After its path ends
// at T_j an agent holds its goal cell forever ("goal-hold"): it claims that
// cell at every step t >= T_j.
//
// Storage: the first steps of a small map (dense_steps(): as many as fit in
// kDenseBytes) in a dense (t, cell) array, the rest in one step-sorted array
// per cell, so memory grows with the reserved cells, not with horizon x map
// size. Why dense: a hash lookup per generated node was 18% of LaCAM
// --anytime's refinement time on empty-32-32 (perf). Each slot keeps a count and the sum of
// the agent ids: when the count is 1 the sum is the owner, which is all a
// query needs to tell "another agent" from "this agent". Several agents may
// reserve the same slot (soft planners such as LNS2 do); queries then stay
// conservative, never reporting a collision-free step as free.
#include <cstdint>
#include <limits>
#include <vector>

#include "mawpf/model/motion_model.hpp"
#include "mawpf/model/state.hpp"
#include "mawpf/model/step_footprint.hpp"
#include "mawpf/util/zeroed_array.hpp"

namespace mawpf {

class ReservationTable {
 public:
  static constexpr int kNever = std::numeric_limits<int>::max();

  // `model` is not owned and must outlive the table; its collision rule
  // decides what a collision is.
  explicit ReservationTable(const MotionModel& model);

  // Reserves agent `agent`'s path Q_0..Q_T (its states at times 0..T, one step
  // between consecutive states) and its goal-hold of Q_T's cell from step T.
  // An empty path reserves nothing.
  void reserve_path(int agent, const Path& path);
  // Undoes reserve_path for the same agent and path.
  void remove_path(int agent, const Path& path);
  void clear();

  // True when `agent` may take the step from -> to at step t without
  // colliding with any other agent's reservation (own reservations ignored).
  bool is_step_free(int agent, int t, const AgentState& from, const AgentState& to) const;
  // True when `agent` may take the whole path Q_0..Q_T (every step free) and
  // then hold Q_T's cell from step T on (no later reservation crosses it).
  // The agent's own path must not be in the table.
  bool path_fits(int agent, const Path& path) const;
  // Number of collisions of that step with other agents: one per conflicting
  // cell (and one per swap). Zero exactly when is_step_free.
  int count_conflicts(int agent, int t, const AgentState& from, const AgentState& to) const;

  // Last step at which any reserved path (any agent, goal-holds excluded)
  // sweeps `cell` (claims or departs from it); -1 when none does.
  int last_reserved_step(int cell) const;
  // Earliest time T at which `agent` may end at `cell` and hold it forever
  // without a later reservation crossing it; kNever when another agent holds
  // the cell as its goal. Assumes the agent's own path is not in the table.
  int earliest_hold_time(int agent, int cell) const;
  // Agent holding `cell` as its goal (-1 if none) and the step it starts.
  int goal_holder(int cell) const { return holds_[cell].agent_plus_one - 1; }
  int goal_hold_start(int cell) const { return holds_[cell].agent_plus_one > 0 ? holds_[cell].from : kNever; }

  // Last step with any reservation or goal-hold start; -1 when empty. From
  // step max_time() + 1 on, the table is the same at every step.
  int max_time() const;
  std::size_t num_entries() const { return sparse_entries_ + dense_entries_; }
  // Steps kept in the dense array (0 on a large map).
  int dense_steps() const { return dense_steps_; }
  static constexpr std::size_t kDenseBytes = std::size_t{32} << 20;

 private:
  // Count and id-sum of the agents using one (t, cell) in one role.
  struct Slot {
    std::int32_t count = 0;
    std::int64_t agent_sum = 0;
    bool used_by_other(int agent) const { return count > 1 || (count == 1 && agent_sum != agent); }
    // An agent that is not the unique user; -1 when unknown or none.
    int single_other(int agent) const {
      return (count == 1 && agent_sum != agent) ? static_cast<int>(agent_sum) : -1;
    }
  };
  struct CellSlots {
    Slot claimed;
    Slot departed;
    bool empty() const { return claimed.count == 0 && departed.count == 0; }
  };
  class View;  // the index that CollisionRule::visit_collisions reads
  struct Hold {  // all zero = no hold (a ZeroedArray element)
    int agent_plus_one;  // holder + 1, 0: none
    int from;            // first step of the hold, valid when agent_plus_one > 0
  };
  struct TimedSlots {
    std::int32_t t;
    CellSlots slots;
  };

  const CellSlots* find(int t, int cell) const;
  CellSlots& slot_for_update(int t, int cell);
  void erase_sparse(int t, int cell);
  int previous_use(int cell, int t) const;  // last step before t with a slot; -1 if none
  // Adds `delta` (+1 or -1) of `agent` to every slot of one step.
  void update_step(int agent, int t, const AgentState& from, const AgentState& to, int delta);
  void update_slot(int agent, int t, int cell, bool claimed, int delta);
  void set_hold(int agent, int cell, int from, bool add);
  bool held_by_other(int agent, int t, int cell) const {
    const Hold& h = holds_[cell];
    return h.agent_plus_one > 0 && h.agent_plus_one != agent + 1 && t >= h.from;
  }

  const MotionModel* model_;
  CollisionRule rule_;
  // Steps >= dense_steps_: per cell, its non-empty slots sorted by step
  // (sized at the first such step). Why not a hash map of (t, cell): on
  // warehouse-20-40-10-2-2 (18 dense steps) std::unordered_map's lookups
  // were 30% of anytime LaCAM's refinement; a cell has few uses, so one
  // short sorted array per cell is a cache miss or two.
  std::vector<std::vector<TimedSlots>> timelines_;
  std::size_t sparse_entries_ = 0;
  int num_cells_;
  int dense_steps_;
  // [t * num_cells_ + cell] for t < dense_steps_, allocated at the first
  // dense use; calloc'd (ZeroedArray), so only the pages of used steps are
  // ever touched, and clear() zeroes rows below dense_rows_used_ only.
  ZeroedArray<CellSlots> dense_;
  int dense_rows_used_ = 0;
  std::size_t dense_entries_ = 0;  // non-empty CellSlots in dense_
  // Per cell, zero pages until used (util/zeroed_array.hpp): no per-cell
  // writes before the first deadline check on a 1,000 x 1,000 map.
  ZeroedArray<Hold> holds_;
  ZeroedArray<int> last_step_plus_one_;  // last step with a slot + 1, 0 if none
  int last_step(int cell) const { return last_step_plus_one_[cell] - 1; }
  void set_last_step(int cell, int t) { last_step_plus_one_[cell] = t + 1; }
  std::vector<int> entries_per_step_;   // number of (cell, role) uses per step
  std::vector<int> hold_starts_;        // one entry per active goal-hold
};

}  // namespace mawpf
