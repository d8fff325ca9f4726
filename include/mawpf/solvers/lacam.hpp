#pragma once
// LaCAM for MAWPF (paper, Algorithm "LaCAM for MAWPF"): depth-first
// high-level search over configurations with lazily grown low-level
// constraint trees and PIBT for MAWPF as the configuration generator.
//
//  - High level: a stack of nodes (index-based, parent index), an explored
//    table keyed by the whole configuration (cell, heading, speed of every
//    agent, packed as MotionModel state indices). A known configuration is
//    skipped (no reinsert).
//  - Low level: per node a FIFO of constraint nodes (BFS over the constraint
//    tree). A constraint node of depth d fixes the next state (Q_1) of the
//    first d agents of the node's priority order; its children fix agent
//    order[d] to each successor of its current state (stop-path step
//    included) that is not a dead end and can still reach the goal, in a
//    random order from the solver's seeded rng.
//  - Successors: rolling horizon (default) takes Q_1 of the generator's L
//    configurations; --macro takes all L (the edge is the whole sequence and
//    the new node is Q_L). A constraint node that fixes every agent does not
//    call PIBT: its Q_1 is taken as is when the single step is collision-free.
//    Hence every legal successor configuration is eventually generated, and
//    an exhausted search proves the instance unsolvable (both modes).
//  - Restarts (not in the paper; DFS runtimes are heavy-tailed when a few
//    agents get entangled deep in the tree): after 150000 PIBT calls (a
//    deterministic measure of work, about half a second) without a new node of
//    smaller sum of distances, the root is pushed on top of the stack
//    again, the patience doubling each time. Nodes and the explored table
//    are kept, so completeness is unaffected. Stat "restarts".
//  - Priorities per node as in LaCAM: copied from the parent, +1 per agent
//    away from its goal, reset to the fractional tie-breaker at the goal.
#include "mawpf/solvers/solver.hpp"

namespace mawpf::lacam {

Result solve(const Instance& instance, const SolveOptions& options);

}  // namespace mawpf::lacam
