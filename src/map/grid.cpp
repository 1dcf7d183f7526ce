#include <stdexcept>
#include <string_view>

#include <clfnav/core/fields.hpp>
#include <clfnav/map/grid.hpp>

namespace clfnav::map {

ValidationError GridGeometry::validate() const {
  const auto check = [](std::string_view key, double value, const Range& range) -> ValidationError {
    if (range.contains(value)) return std::nullopt;
    return range_error("grid_geometry", key, value, range);
  };
  if (auto e = check("resolution", resolution, closed(1e-6, 100))) return e;
  const Range finite{};  // (-inf, inf)
  if (auto e = check("origin.x", origin.x, finite)) return e;
  if (auto e = check("origin.y", origin.y, finite)) return e;
  constexpr int kMaxSide = 1 << 16;
  if (width < 1 || width > kMaxSide) {
    return range_error("grid_geometry", "width", width, closed(1, kMaxSide));
  }
  if (height < 1 || height > kMaxSide) {
    return range_error("grid_geometry", "height", height, closed(1, kMaxSide));
  }
  if (cell_count() > (std::size_t{1} << 28)) {
    return "grid_geometry: " + std::to_string(width) + " x " + std::to_string(height) +
           " cells is too large: at most 2^28 cells";
  }
  return std::nullopt;
}

GridMap::GridMap(const GridGeometry& geometry) : geometry_(geometry) {
  throw_if_invalid(geometry.validate());
}

LayerId GridMap::add_layer(std::string_view name, float fill) {
  if (name.empty()) throw std::invalid_argument("GridMap: a layer name must not be empty");
  if (find_layer(name)) {
    throw std::invalid_argument("GridMap: layer '" + std::string(name) + "' already exists");
  }
  names_.emplace_back(name);
  data_.emplace_back(geometry_.cell_count(), fill);
  return {names_.size() - 1};
}

std::optional<LayerId> GridMap::find_layer(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return LayerId{i};
  }
  return std::nullopt;
}

LayerId GridMap::layer_id(std::string_view name) const {
  if (auto id = find_layer(name)) return *id;
  std::string known;
  for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
  throw std::out_of_range("GridMap: no layer '" + std::string(name) +
                          "' (layers: " + (known.empty() ? "none" : known) + ")");
}

LayerId GridMap::ensure_layer(std::string_view name, float fill) {
  if (auto id = find_layer(name)) return *id;
  return add_layer(name, fill);
}

}  // namespace clfnav::map
