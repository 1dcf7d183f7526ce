#include <clfnav/planning/node_index.hpp>

namespace clfnav::planning {

void NodeIndex::reset(Vec2 lo, Vec2 hi, double cell) {
  lo_ = lo;
  cell_ = cell > 0.0 ? cell : 1.0;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x - lo.x) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y - lo.y) / cell_)));
  buckets_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  count_ = 0;
}

void NodeIndex::clear() {
  for (auto& b : buckets_) b.clear();
  count_ = 0;
}

void NodeIndex::insert(NodeId id, Vec2 p) {
  buckets_[static_cast<std::size_t>(bucket_y(p.y)) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(bucket_x(p.x))]
      .push_back(id);
  ++count_;
}

void NodeIndex::move(NodeId id, Vec2 from, Vec2 to) {
  const std::size_t a = static_cast<std::size_t>(bucket_y(from.y)) * static_cast<std::size_t>(nx_) +
                        static_cast<std::size_t>(bucket_x(from.x));
  const std::size_t b = static_cast<std::size_t>(bucket_y(to.y)) * static_cast<std::size_t>(nx_) +
                        static_cast<std::size_t>(bucket_x(to.x));
  if (a == b) return;
  auto& old_bucket = buckets_[a];
  old_bucket.erase(std::remove(old_bucket.begin(), old_bucket.end(), id), old_bucket.end());
  buckets_[b].push_back(id);
}

}  // namespace clfnav::planning
