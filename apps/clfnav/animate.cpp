#include "clfnav/animate.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <sys/wait.h>

#include <clfnav/viz/path.hpp>

#include "clfnav/map_render.hpp"

namespace clfnav::app {

viz::Bounds run_view(const map::GridMap& truth, const scenario::LoadedWorld& world,
                     const system::SimResult& r) {
  std::vector<Vec2> points{world.start.position()};
  points.insert(points.end(), world.goals.begin(), world.goals.end());
  for (const auto& s : r.trajectory) points.push_back(s.pose.position());
  return map_view(truth, points);
}

void write_animation(const std::string& path, const map::GridMap& truth,
                     const scenario::LoadedWorld& world, const system::SimResult& r,
                     const std::string& title, double frame_dt, int fps) {
  if (r.trajectory.empty()) throw std::runtime_error("animation: the run has no trajectory");
  const viz::Bounds view = run_view(truth, world, r);
  const double aspect = (view.y_max - view.y_min) / (view.x_max - view.x_min);
  // H.264 with 4:2:0 chroma needs even sizes.
  const int w = 960;
  const int h = 2 * (static_cast<int>(std::clamp((w - 150) * aspect + 90.0, 300.0, 1200.0)) / 2);
  const viz::PixelRect rect{0, 0, static_cast<double>(w), static_cast<double>(h)};
  viz::Canvas background(w, h);
  {
    viz::Axes axes = draw_map_layer(background, rect, truth, MapLayer::kCost, title, 1.0, view);
    axes.dot(world.start.position(), 5.0, {0.1, 0.6, 0.1});
    for (const Vec2& goal : world.goals) axes.cross(goal, 12.0, {0.95, 0.3, 0.0}, 3.0);
    axes.finish();
  }
  const std::string command = fmt::format(
      "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt bgr0 -s {}x{} -r {} -i - "
      "-c:v libx264 -pix_fmt yuv420p -preset veryfast '{}'",
      w, h, fps, path);
  std::FILE* pipe = ::popen(command.c_str(), "w");
  if (pipe == nullptr) throw std::runtime_error("animation: cannot start ffmpeg");
  viz::Canvas frame(w, h);
  bool ok = true;
  std::size_t sample = 0, cycle = 0;
  std::vector<Vec2> path_so_far;
  const double t_end = r.trajectory.back().t;
  for (double t = 0.0; ok && t <= t_end + 1e-9; t += frame_dt) {
    while (sample + 1 < r.trajectory.size() && r.trajectory[sample + 1].t <= t) {
      path_so_far.push_back(r.trajectory[sample].pose.position());
      ++sample;
    }
    while (cycle + 1 < r.cycles.size() && r.cycles[cycle + 1].t <= t) ++cycle;
    frame.copy_from(background);
    // Axes only map data to pixels here; the background holds the frame and ticks.
    viz::Axes axes = map_axes(frame, rect, truth, title, view);
    const system::TrajectorySample& now = r.trajectory[sample];
    if (!r.cycles.empty()) {
      const map::GridGeometry& l = r.cycles[cycle].local;
      const Vec2 lo = l.origin;
      const std::vector<Vec2> square{lo, lo + Vec2{l.size_x(), 0},
                                     lo + Vec2{l.size_x(), l.size_y()}, lo + Vec2{0, l.size_y()}};
      axes.polygon(square, {0.3, 0.6, 1.0, 0.9}, 1.5);
      axes.cross(r.cycles[cycle].goal, 9.0, {0.1, 0.8, 0.2}, 2.5);
    }
    for (const system::MoverTrack& m : r.movers) {
      if (sample < m.positions.size())
        axes.polygon(circle_points(m.positions[sample], m.radius), {0.8, 0.45, 1.0}, 2.5);
    }
    path_so_far.push_back(now.pose.position());
    axes.line(path_so_far, {0.85, 0.1, 0.1}, 2.0);
    path_so_far.pop_back();
    axes.arrow(now.pose.position(), now.pose.theta, 0.6, {0.85, 0.1, 0.1}, 2.5);
    frame.text(12.0, static_cast<double>(h) - 12.0, fmt::format("t = {:.1f} s", now.t), 15.0);
    ok = frame.write_bgrx(pipe);
  }
  const int status = ::pclose(pipe);
  if (!ok || status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(
        fmt::format("animation: ffmpeg failed writing '{}' (is ffmpeg with libx264 installed? "
                    "scripts/install_deps.sh installs it)",
                    path));
  }
}

}  // namespace clfnav::app
