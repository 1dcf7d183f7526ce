#include <vector>

#include <clfnav/viz/path.hpp>

namespace clfnav::viz {

void draw_posed_path(Axes& axes, std::span<const Pose2> poses, Color color, double arrow_spacing,
                     double arrow_length, double width_px) {
  if (poses.empty()) return;
  std::vector<Vec2> points;
  points.reserve(poses.size());
  for (const Pose2& p : poses) points.push_back(p.position());
  axes.line(points, color, width_px);
  double since_arrow = arrow_spacing;  // draw one at the start
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) since_arrow += (points[i] - points[i - 1]).norm();
    if (since_arrow >= arrow_spacing) {
      axes.arrow(points[i], poses[i].theta, arrow_length, color);
      since_arrow = 0.0;
    }
  }
}

}  // namespace clfnav::viz
