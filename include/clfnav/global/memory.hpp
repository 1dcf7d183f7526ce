#pragma once
/// @file
/// Map memory of the global layer (beyond the paper: its Sec. VII names a
/// global planner as future work; move_base and Nav2 keep such a layer): a
/// persistent world-frame grid that remembers what the robot's local maps
/// showed. Each memory cell covers factor x factor cells of the world grid
/// (same origin), so a local map, which is aligned with the world grid, maps
/// onto whole memory cells. Observed cells overwrite what was remembered;
/// cells never seen stay unseen. The memory can be seeded with a prior map.

#include <cstdint>
#include <span>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/map/grid.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::global {

/// What the memory knows of a cell.
enum class Knowledge : std::uint8_t {
  kUnseen = 0,   ///< never observed (optimistic: walkable at a penalty).
  kFree = 1,     ///< observed and walkable.
  kBlocked = 2,  ///< observed obstacle or hole, or marked by a recovery.
};

/// The persistent world-frame grid of the global layer.
class MapMemory {
 public:
  MapMemory() = default;
  /// A memory over the rectangle of @p world: cells of @p factor x @p factor
  /// world cells, ceil(width / factor) x ceil(height / factor) of them (a
  /// partial last row or column is a whole memory cell), every cell unseen.
  /// Throws ParameterError when @p factor < 1 or @p world is invalid.
  MapMemory(const map::GridGeometry& world, int factor);

  /// The factor giving memory cells of about @p resolution [m] over @p world:
  /// max(1, round(resolution / world.resolution)).
  [[nodiscard]] static int factor_for(const map::GridGeometry& world, double resolution) noexcept;

  [[nodiscard]] const map::GridGeometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] int factor() const noexcept { return factor_; }
  [[nodiscard]] std::span<const Knowledge> knowledge() const noexcept { return knowledge_; }
  /// [m] mean smoothed elevation of the cell's known world cells; NaN when unknown.
  [[nodiscard]] std::span<const float> elevation() const noexcept { return elevation_; }
  /// [1] largest slope of the cell's known world cells; NaN when unknown.
  [[nodiscard]] std::span<const float> slope() const noexcept { return slope_; }
  /// Cells a recovery marked as blocked (they stay kBlocked whatever is observed
  /// until clear_marks()).
  [[nodiscard]] std::span<const std::uint8_t> marked() const noexcept { return marked_; }
  /// Number of cells that are not kUnseen.
  [[nodiscard]] std::size_t seen_count() const noexcept;

  /// Seeds every cell from @p world, a grid of the geometry given to the
  /// constructor holding the layers compute_derived_layers() writes ("class",
  /// "elevation_smoothed", "slope"): the prior map. A memory cell is kBlocked
  /// when any of its world cells is not walkable (map::is_walkable), else
  /// kFree. Throws std::invalid_argument when the geometry or a layer does not match.
  void seed_from_prior(const map::GridMap& world);

  /// Writes what @p local shows into the memory; returns the linear indices
  /// of the memory cells whose content changed (knowledge, elevation by more
  /// than 0.01 m or slope by more than 0.01), in increasing order. Only memory
  /// cells whose world cells all lie inside the local map, at least @p border
  /// [m] from its edge, are written (smoothing and slopes are not exact at a
  /// crop's edge). Of a memory cell's world cells, kShadow (behind a glass wall)
  /// and kOutside count as not observed; the cell is kBlocked when any observed
  /// one is not walkable, kFree when all observed ones are walkable, and kept
  /// as it was when none is observed. Marked cells stay kBlocked. The local map
  /// must be aligned with the world grid the memory was made for (it is when
  /// LocalMapBuilder cropped it from that grid); throws std::invalid_argument otherwise.
  std::vector<std::uint32_t> update(const map::LocalMap& local, double border);

  /// Marks every memory cell whose centre lies within @p radius [m] of
  /// @p center as blocked (a recovery's "this way does not go"); returns the
  /// cells that changed, in increasing order.
  std::vector<std::uint32_t> mark_blocked(Vec2 center, double radius);
  /// Removes every mark (cells return to what was last observed, kUnseen when
  /// never observed); returns the cells that changed, in increasing order.
  std::vector<std::uint32_t> clear_marks();

 private:
  map::GridGeometry geometry_;
  map::GridGeometry world_;
  int factor_{1};
  std::vector<Knowledge> knowledge_;
  std::vector<Knowledge> observed_;  ///< last observation, under the marks.
  std::vector<float> elevation_;
  std::vector<float> slope_;
  std::vector<std::uint8_t> marked_;
};

}  // namespace clfnav::global
