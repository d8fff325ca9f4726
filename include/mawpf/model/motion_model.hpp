#pragma once
// The one owner of the MAWPF kinematics (SPEC sections 3 and 5): motion
// primitives per (heading, speed), successors and predecessors of a state,
// swept cells and footprint of a step, and the stop path. Solvers and the
// validator share it (the validator only its geometry).
#include <cstdint>
#include <span>
#include <vector>

#include "mawpf/model/grid.hpp"
#include "mawpf/model/state.hpp"
#include "mawpf/model/step_footprint.hpp"

namespace mawpf {

// One movement + speed change from (h, v): the other end (heading, speed) and
// the number of cells advanced along the cardinal heading (0 for stay/rotate).
struct Primitive {
  std::uint8_t heading;
  std::uint8_t speed;
  std::uint8_t move;
  std::uint8_t local;      // local slot of (heading, speed), see MotionModel::index
  std::uint8_t direction;  // cardinal direction of the move (of the origin heading)
};

class MotionModel {
 public:
  // `grid` is not owned and must outlive the model.
  MotionModel(const Grid& grid, ModelParams params);

  const Grid& grid() const { return *grid_; }
  const ModelParams& params() const { return params_; }
  int vmax() const { return params_.vmax; }
  int trot() const { return params_.trot; }
  int num_headings() const { return params_.num_headings(); }
  bool is_cardinal(int heading) const { return params_.is_cardinal(heading); }

  // Dense indexing of the state graph: passable cells x local (h, v) slots.
  // Local slots: 4 cardinal headings x (Vmax+1) speeds, then 4*(Trot-1) others.
  int states_per_cell() const { return states_per_cell_; }
  std::size_t num_states() const {
    return static_cast<std::size_t>(num_passable_) * states_per_cell_;
  }
  std::uint32_t index(const AgentState& s) const {
    return static_cast<std::uint32_t>(passable_index_[s.cell]) * states_per_cell_ +
           local_index(s.heading, s.speed);
  }
  AgentState state_at(std::uint32_t index) const;
  // The (heading, speed) of a local slot (index % states_per_cell()) and its
  // cardinal direction (-1 when the heading is not cardinal), from a table:
  // the far-field estimate of capped tables reads it per candidate.
  struct LocalSlot {
    std::uint8_t heading;
    std::uint8_t speed;
    std::int8_t direction;
  };
  const LocalSlot& local_slot(std::uint32_t local) const { return local_slots_[local]; }
  int cell_of_passable(std::uint32_t passable) const { return passable_cells_[passable]; }
  // True when the state is inside the model: passable cell, heading and speed
  // in range, v > 0 only on cardinal headings.
  bool is_valid_state(const AgentState& s) const;

  // Forward primitives from (h, v), and reverse ones into (h, v) (their
  // `heading`/`speed` are the *origin*). Passability is not checked here.
  std::span<const Primitive> primitives(int heading, int speed) const {
    return forward_[slot(heading, speed)];
  }
  std::span<const Primitive> reverse_primitives(int heading, int speed) const {
    return reverse_[slot(heading, speed)];
  }
  // The same reverse primitives, addressed by the local slot of the target.
  std::span<const Primitive> reverse_primitives_of_local(int local) const { return reverse_by_local_[local]; }

  // Raw access for tight loops over dense indices (distance tables).
  int cell_of_index(std::uint32_t index) const { return passable_cells_[passable_of_index(index)]; }
  // index / states_per_cell(), a shift when that is a power of two (16 at
  // Vmax = 2, Trot = 2): the tables' inner loop divides once per expansion.
  std::uint32_t passable_of_index(std::uint32_t index) const {
    return per_cell_shift_ >= 0 ? index >> per_cell_shift_ : index / static_cast<std::uint32_t>(states_per_cell_);
  }
  int passable_index(int cell) const { return passable_index_[cell]; }
  // The passable indices of the 4-connected neighbours of passable index p,
  // E N W S (kNoNeighbour where blocked): the cell searches of large maps
  // walk these without going through grid cells (CellDistances).
  static constexpr std::uint32_t kNoNeighbour = 0xFFFFFFFFu;
  const std::uint32_t* passable_neighbours(std::size_t p) const { return neighbours_.data() + p * 4; }

  // Cells advanced one unit along cardinal direction d (0=E,1=N,2=W,3=S).
  int delta(int direction) const { return delta_[direction]; }
  // Passable cells directly ahead of `cell` along d, capped at Vmax.
  int free_run(int cell, int direction) const { return run_[cell * 4 + direction]; }

  // Calls f(next) for every legal successor whose swept cells are passable.
  template <class F>
  void for_each_successor(const AgentState& s, F&& f) const {
    const int dir = params_.direction(s.heading);
    for (const Primitive& p : primitives(s.heading, s.speed)) {
      if (p.move > 0 && free_run(s.cell, dir) < p.move) continue;
      f(AgentState{s.cell + p.move * delta_[dir & 3], p.heading, p.speed});
    }
  }
  // As for_each_predecessor, straight on dense indices without building
  // AgentStates (the hot loop of every distance table): calls f(prev,
  // passable index of prev's cell) for every state with a legal, passable
  // step into the state of dense index `to`.
  template <class F>
  void for_each_predecessor_index(std::uint32_t to, F&& f) const {
    const std::uint32_t to_passable = passable_of_index(to);
    const int cell = passable_cells_[to_passable];
    const auto local = static_cast<int>(to - to_passable * static_cast<std::uint32_t>(states_per_cell_));
    for (const Primitive& p : reverse_primitives_of_local(local)) {
      int from_cell = cell;
      if (p.move > 0) {
        if (free_run(cell, (p.direction + 2) & 3) < p.move) continue;
        from_cell -= p.move * delta_[p.direction];
      }
      const auto passable = static_cast<std::uint32_t>(passable_index_[from_cell]);
      f(passable * static_cast<std::uint32_t>(states_per_cell_) + p.local, passable);
    }
  }
  // Calls f(prev) for every state with a legal, passable step into s.
  template <class F>
  void for_each_predecessor(const AgentState& s, F&& f) const {
    for (const Primitive& p : reverse_primitives(s.heading, s.speed)) {
      int from_cell = s.cell;
      if (p.move > 0) {
        const int dir = params_.direction(p.heading);
        if (free_run(s.cell, (dir + 2) & 3) < p.move) continue;
        from_cell -= p.move * delta_[dir];
      }
      f(AgentState{from_cell, p.heading, p.speed});
    }
  }
  std::vector<AgentState> successors(const AgentState& s) const;

  // Swept cells of the straight segment from `from` to `to` (both ends), in
  // order from `from`. Only meaningful for cells on one row or column.
  template <class F>
  void for_each_swept_cell(int from, int to, F&& f) const {
    f(from);
    if (from == to) return;
    const int fx = grid_->x(from), fy = grid_->y(from), tx = grid_->x(to), ty = grid_->y(to);
    const int step = (fy == ty) ? (tx > fx ? 1 : -1) : (ty > fy ? grid_->width() : -grid_->width());
    for (int c = from; c != to;) {
      c += step;
      f(c);
    }
  }
  std::vector<int> swept_cells(int from, int to) const;

  // The cells of the legal step from -> to (SPEC 3: the agent first advances
  // from.speed cells along from.heading, then changes speed), for the
  // collision rule of step_footprint.hpp. Staying on the cell (also the
  // goal-hold step last -> last) occupies the start cell only.
  StepFootprint footprint(const AgentState& from, const AgentState& to) const {
    if (from.cell == to.cell) return StepFootprint{from.cell, 0, 0};
    return StepFootprint{from.cell, delta_[params_.direction(from.heading) & 3], from.speed};
  }

  // Stop path: forward+decelerate until v = 0. Returns the states after s
  // (empty when v = 0). `stop_path_is_free` tells whether all its swept cells
  // are passable; a state without a free stop path is a dead end.
  std::vector<AgentState> stop_path(const AgentState& s) const;
  bool stop_path_is_free(const AgentState& s) const;
  AgentState next_on_stop_path(const AgentState& s) const;

 private:
  int slot(int heading, int speed) const { return heading * (params_.vmax + 1) + speed; }
  // From a table where (heading, speed) is in range: index() is on every hot
  // path (rankings, path checks, table reads), and the formula divides twice.
  int local_index(int heading, int speed) const {
    if (heading < num_headings() && speed <= params_.vmax) return local_of_[slot(heading, speed)];
    return local_formula(heading, speed);
  }
  AgentState local_state(int local) const;  // the formula behind local_slots_ (cell 0)
  int local_formula(int heading, int speed) const {
    if (heading % params_.trot == 0) return (heading / params_.trot) * (params_.vmax + 1) + speed;
    return 4 * (params_.vmax + 1) + heading - heading / params_.trot - 1;
  }
  void build_primitives();

  const Grid* grid_;
  ModelParams params_;
  int states_per_cell_;
  int per_cell_shift_ = -1;  // log2(states_per_cell_) when a power of two
  int num_passable_ = 0;
  int delta_[4];
  std::vector<std::int32_t> passable_index_;  // cell -> index among passable cells
  std::vector<std::int32_t> passable_cells_;  // index -> cell
  std::vector<std::uint8_t> run_;             // cell*4+dir -> free cells ahead (<= Vmax)
  std::vector<std::uint32_t> neighbours_;     // passable index*4+dir -> passable index
  std::vector<LocalSlot> local_slots_;         // local slot -> heading, speed, direction
  std::vector<std::uint8_t> local_of_;          // slot(heading, speed) -> local slot
  std::vector<std::vector<Primitive>> forward_;
  std::vector<std::vector<Primitive>> reverse_;
  std::vector<std::vector<Primitive>> reverse_by_local_;
};

}  // namespace mawpf
