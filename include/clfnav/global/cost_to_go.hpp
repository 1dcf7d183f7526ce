#pragma once
/// @file
/// The cost-to-go field of the global layer: the cost of the cheapest
/// 8-connected path from every memory cell to the goal (Dijkstra's algorithm
/// from the goal over the memory grid, with a radix heap), repaired
/// incrementally when a few memory cells change (the affected subtree is
/// invalidated and re-propagated from its boundary; cheaper cells propagate
/// their decrease: the values equal a full recomputation's, as D* Lite's do).
///
/// Per-metre cost of a cell (a step between neighbours a, b of length s costs
/// s (w_a + w_b) / 2; a diagonal step needs both orthogonal cells passable, no
/// corner cutting):
///   w = 1 + k_traversability (k_s C_s + (C_e - e_ref))        terrain (valleys
///         beat crests: e_ref is the lowest known elevation when compute() ran;
///         unknown terrain counts 0)
///     + unknown_penalty                                         on unseen cells
///     + margin_penalty   where c < footprint + margin           the band the local
///                                                               planner does not walk
/// with c the exact distance from the cell centre to the nearest blocked cell's
/// square (capped at footprint + margin). A cell whose footprint disc overlaps
/// a blocked square (c < footprint), a blocked cell and every cell outside the
/// memory are impassable (w = +inf): the same rule as
/// shared/tools/footprint_optimum.py (both tests less FieldParams::coarsening
/// when a memory cell stands for several world cells).

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/map/grid.hpp>

namespace clfnav::global {

/// Parameters of the cost-to-go field.
struct FieldParams {
  /// [m] robot disc radius: cells whose disc overlaps a blocked cell's square are impassable,
  /// [0, 2].
  double footprint{0.2};
  /// [m] band beyond the footprint with a penalty (the system uses the planner's
  /// clearance_margin), [0, 2].
  double margin{0.15};
  /// [1] extra cost per metre in the band (clearance below footprint + margin): passable, but
  /// the local planner only walks it to leave a tight start, >= 0.
  double margin_penalty{50.0};
  double unknown_penalty{1.0};   ///< [1] extra cost per metre on unseen cells, >= 0.
  double k_traversability{1.0};  ///< [1/m] weight of the terrain term, >= 0.
  double k_s{1.0};               ///< [m] weight of the slope C_s in the terrain term, >= 0.
  /// [m] how much farther a memory cell's blocked square can reach than the
  /// world cells it stands for ((factor - 1) x world resolution): the footprint
  /// and band tests are lowered by it, so that a coarse memory does not close
  /// passages the world leaves open, [0, 1].
  double coarsening{0.0};

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// Cost-to-go from every memory cell to one goal.
class CostToGoField {
 public:
  /// Throws ParameterError for invalid @p params.
  explicit CostToGoField(const FieldParams& params);

  /// Full computation towards @p goal (a world position) over @p memory:
  /// clearances, weights and Dijkstra from the goal's cell. The goal's cell is
  /// the source (value 0) even when it is impassable (a goal inside the margin
  /// band stays reachable from its passable neighbours). Returns false, and
  /// leaves every value +inf, when @p goal lies outside the memory or is not finite.
  bool compute(const MapMemory& memory, Vec2 goal);

  /// Repairs the field after the memory cells @p changed (linear indices, any
  /// order, duplicates allowed) changed; @p memory is the same memory, updated.
  /// Recomputes the clearances and weights within footprint + margin of the
  /// changed cells and the values of every cell whose cheapest path changed.
  /// Afterwards every value equals what compute() would give (to 1e-9
  /// relative). Returns the number of cells whose value was recomputed.
  /// Without a valid field (no compute() yet), does nothing and returns 0.
  std::size_t repair(const MapMemory& memory, std::span<const std::uint32_t> changed);

  /// Lazy repairs, as D* Lite focuses its search on the robot: with a focus,
  /// repair() settles the values up to the least value within @p radius [m]
  /// of @p p plus @p slack [m] and leaves the rest of its propagation pending
  /// for later repairs (a repair with nothing changed continues it when the
  /// focus moved on). Values at most settled_bound() are exact; larger ones are
  /// upper bounds (or +inf) until settled. Without a focus (the default, or
  /// after clear_focus()) every repair settles everything. Call after compute().
  void set_focus(Vec2 p, double radius, double slack);
  void clear_focus() noexcept { focus_.clear(); }
  /// Finishes every pending propagation: all values exact.
  void settle();
  /// Values up to this are exact (+inf: all are).
  [[nodiscard]] double settled_bound() const noexcept { return settled_bound_; }

  /// True after a successful compute().
  [[nodiscard]] bool valid() const noexcept { return valid_; }
  [[nodiscard]] Vec2 goal() const noexcept { return goal_; }
  [[nodiscard]] const map::GridGeometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] const FieldParams& params() const noexcept { return params_; }
  /// Incremented by every compute() and by every repair() that changed a value.
  [[nodiscard]] std::uint64_t revision() const noexcept { return revision_; }

  /// Cost-to-go at @p p's cell; +inf when unreachable, outside or no field.
  [[nodiscard]] double at(Vec2 p) const noexcept;
  /// Values by linear cell index (+inf: unreachable or impassable).
  [[nodiscard]] std::span<const double> values() const noexcept { return value_; }
  /// Per-metre cost by linear cell index (+inf: impassable).
  [[nodiscard]] std::span<const float> weights() const noexcept { return weight_; }
  /// [m] distance from each cell centre to the nearest blocked cell's square,
  /// capped at footprint + margin + one cell (0 on blocked cells). Cells outside the memory
  /// count as blocked, so the cells within the footprint of the memory's edge are impassable.
  [[nodiscard]] std::span<const float> clearances() const noexcept { return clearance_; }
  /// True when the cell's footprint disc is clear of blocked squares.
  [[nodiscard]] bool passable(std::size_t cell) const noexcept {
    return weight_[cell] < std::numeric_limits<float>::infinity();
  }

  /// The cheapest path from @p p to the goal as the centres of the memory
  /// cells it visits (first: @p p's cell, last: the goal's cell), following
  /// each cell's cheapest neighbour; empty when at(p) is +inf. At most
  /// @p max_points points.
  [[nodiscard]] std::vector<Vec2> path_from(
      Vec2 p, std::size_t max_points = std::numeric_limits<std::size_t>::max()) const;

 private:
  FieldParams params_;
  map::GridGeometry geometry_;
  Vec2 goal_;
  bool valid_{false};
  std::uint64_t revision_{0};
  float e_ref_{0.0f};
  std::vector<float> clearance_;
  std::vector<float> weight_;
  std::vector<double> value_;
  std::vector<std::int32_t> parent_;  ///< next cell towards the goal (-1: none), padded index.

  // Private working state. The Dijkstra arrays are padded by one ring of
  // impassable cells (stride width + 2) so that neighbour look-ups need no
  // bounds checks; values() and weights() are the unpadded copies.
  friend class CostToCome;
  void compute_clearance_and_weights(const MapMemory& memory);
  [[nodiscard]] float cell_weight(const MapMemory& memory, std::size_t cell, float clearance,
                                  float& base) const noexcept;
  /// Pops and relaxes until @p heap is empty or, with @p bounded, its least
  /// key exceeds focus_bound(); returns the key it stopped at (+inf: empty).
  template <bool kTrack, class Heap>
  double propagate(Heap& heap, bool bounded = false);
  /// Dijkstra from the goal alone by buckets of half the least step cost (exact: no step
  /// stays in its bucket); false when the weights span too many buckets.
  bool propagate_buckets();
  struct Offset {
    int dx, dy;
    float distance;
  };
  int stride_{0};                       ///< padded row length, width + 2.
  std::int32_t goal_cell_{-1};          ///< padded index of the goal's cell.
  float cap_{0.0f};                     ///< clearance cap, footprint + margin + one cell.
  float impassable_below_{0.0f};        ///< clearance values below this are < footprint.
  int reach_{0};                        ///< stencil half-width in cells.
  std::vector<Offset> stencil_;         ///< offsets (and distances) closer than the cap.
  std::vector<float> base_;             ///< weight without the margin term (+inf on blocked cells).
  std::vector<float> padded_weight_;    ///< weights, padded.
  std::vector<double> padded_value_;    ///< values, padded.
  std::vector<std::uint32_t> region_;   ///< repair: stamps (region), padded.
  std::vector<std::uint32_t> invalid_;  ///< repair: stamps (invalidated), padded.
  std::vector<std::uint32_t> touched_;  ///< repair: stamps (value assigned), padded.
  std::vector<std::int32_t> touched_list_;
  std::vector<std::int32_t> focus_;  ///< padded cells of the focus disc (empty: none).
  double focus_slack_{0.0};
  /// A pending relaxation of a repair: (value, padded cell).
  struct Pending {
    double key;
    std::int32_t cell;
  };
  /// The repairs' binary min-heap, kept between lazy repairs (stale entries,
  /// whose key no longer is the cell's value, are skipped and compacted away).
  std::vector<Pending> pending_;
  double settled_bound_{std::numeric_limits<double>::infinity()};
  /// Least focus value + slack (+inf without a focus or when no focus cell is reached).
  [[nodiscard]] double focus_bound() const noexcept;
  /// True when pending_ holds an entry that is not stale.
  [[nodiscard]] bool has_pending() const noexcept;
  /// Propagates pending_ (bounded by the focus or not), keeps what is left,
  /// copies the touched values out; returns the number touched.
  std::size_t finish(bool bounded);
  std::uint32_t stamp_{0};
};

/// Cost-to-come from one position within a rectangular window (the local
/// map's), over the same weights as @p field: Dijkstra from @p from's cell,
/// restricted to the memory cells whose centres lie inside @p window. The
/// start cell is a source even when impassable, and from an impassable cell
/// the search may enter an impassable, not blocked cell whose clearance is not
/// lower than its own (the way out of a tight start), charged the largest
/// per-metre cost of the band.
class CostToCome {
 public:
  /// Computes; returns false (every value +inf) when @p from lies outside the
  /// field's memory or is not finite. @p field must stay alive and unchanged
  /// while at() is used.
  bool compute(const CostToGoField& field, Vec2 from, const map::GridGeometry& window);
  /// Cost-to-come at @p p's memory cell; +inf when unreached or outside the window.
  [[nodiscard]] double at(Vec2 p) const noexcept;

 private:
  const CostToGoField* field_{nullptr};
  int x0_{0}, y0_{0}, w_{0}, h_{0};  ///< window in memory cells.
  std::vector<double> value_;        ///< w_ x h_, row-major.
};

}  // namespace clfnav::global
