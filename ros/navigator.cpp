// C++20 side of the ROS node: clfnav's real-time runner behind the ROS-free
// Navigator interface (ros/navigator.hpp).
#include "navigator.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <clfnav/runtime/realtime.hpp>
#include <clfnav/scenario/scenario.hpp>

namespace clfnav_ros {

using namespace clfnav;

struct Navigator::Impl final : runtime::RobotLink {
  scenario::Scenario scenario;
  mutable std::mutex mutex;  ///< guards everything below but the mission thread.
  std::optional<map::GridMap> map;
  std::optional<std::pair<Pose2, std::chrono::steady_clock::time_point>> pose;
  std::function<void(const Command&)> command_callback;
  std::function<void(const std::string&, const std::string&)> finished_callback;
  PlanView view;
  std::vector<Vec2> subgoals;
  runtime::RunClock clock;  ///< the running mission's clock.
  std::atomic<bool> cancel{false};
  std::jthread mission;

  // RobotLink: read by the runner's threads.
  std::optional<runtime::StampedPose> latest_pose() override {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!pose) return std::nullopt;
    return runtime::StampedPose{pose->first, clock.seconds(pose->second)};
  }
  void send(const reactive::ReactiveOutput& out, double /*t*/) override {
    std::function<void(const Command&)> callback;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      callback = command_callback;
    }
    if (callback) {
      callback({out.command.v_x, out.command.v_y, out.command.yaw_rate,
                out.behavior == reactive::Behavior::kWalk          ? 1
                : out.behavior == reactive::Behavior::kTurnInPlace ? 2
                                                                   : 0});
    }
  }
  bool wants_tree() const override { return true; }
  void cycle(const system::CycleRecord& record, const std::shared_ptr<const planning::Plan>& plan,
             const std::vector<std::vector<Vec2>>& tree) override {
    const std::lock_guard<std::mutex> lock(mutex);
    view.status = std::string(planning::to_string(record.status));
    if (plan) {
      view.trajectory.clear();
      view.wayposes.clear();
      for (const Pose2& p : plan->trajectory) view.trajectory.push_back({p.x, p.y, p.theta});
      for (const Pose2& p : plan->wayposes) view.wayposes.push_back({p.x, p.y, p.theta});
    }
    view.tree_segments.clear();
    for (const auto& edge : tree) {
      for (std::size_t i = 1; i < edge.size(); ++i) {
        view.tree_segments.push_back({edge[i - 1].x, edge[i - 1].y});
        view.tree_segments.push_back({edge[i].x, edge[i].y});
      }
    }
    if (record.subgoal &&
        (view.subgoals.empty() || std::hypot(view.subgoals.back()[0] - record.goal.x,
                                             view.subgoals.back()[1] - record.goal.y) > 1e-6))
      view.subgoals.push_back({record.goal.x, record.goal.y});
  }

  void stop_mission() {
    cancel.store(true);
    if (mission.joinable()) mission.join();
    cancel.store(false);
  }
};

Navigator::Navigator(const std::string& scenario,
                     const std::vector<std::pair<std::string, std::string>>& params)
    : impl_(std::make_unique<Impl>()) {
  try {
    if (!scenario.empty()) impl_->scenario = scenario::load_scenario(scenario);
    for (const auto& [key, value] : params) scenario::apply_override(impl_->scenario, key, value);
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
}

Navigator::~Navigator() {
  impl_->stop_mission();
}

std::vector<std::string> Navigator::parameter_names() {
  return scenario::parameter_names('/');
}

void Navigator::set_map(const Grid& grid) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.elevation.size() != static_cast<std::size_t>(grid.width) * grid.height ||
      (!grid.obstacle.empty() && grid.obstacle.size() != grid.elevation.size()))
    throw std::invalid_argument("map: layer sizes do not match width x height");
  map::GridMap m({grid.resolution, {grid.origin_x, grid.origin_y}, grid.width, grid.height});
  const map::LayerId e = m.add_layer(map::layers::kElevation);
  std::copy(grid.elevation.begin(), grid.elevation.end(), m.layer(e).begin());
  if (!grid.obstacle.empty()) {
    const map::LayerId o = m.add_layer(map::layers::kObstacle);
    std::copy(grid.obstacle.begin(), grid.obstacle.end(), m.layer(o).begin());
  }
  impl_->stop_mission();  // the running mission planned in the old map
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->map = std::move(m);
}

void Navigator::set_pose(const Pose& pose) {
  const Pose2 p{pose.x, pose.y, pose.yaw};
  if (!p.is_finite()) return;  // never act on a non-finite pose: it goes stale instead
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->pose = std::make_pair(p, std::chrono::steady_clock::now());
}

bool Navigator::set_goal(double x, double y, std::string& why) {
  impl_->stop_mission();
  std::optional<Pose2> start;
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->map) {
      why = "no map yet";
      return false;
    }
    if (!impl_->pose) {
      why = "no pose yet";
      return false;
    }
    start = impl_->pose->first;
    impl_->view = PlanView{};
  }
  if (!std::isfinite(x) || !std::isfinite(y)) {
    why = "goal is not finite";
    return false;
  }
  impl_->clock = runtime::RunClock();
  impl_->mission = std::jthread([this, x, y, start = *start] {
    Impl& s = *impl_;
    scenario::LoadedWorld world{*s.map, start, {{x, y}}, s.scenario.map};
    system::SimConfig config;
    std::string status, reason;
    try {
      config = scenario::make_sim_config(s.scenario, world, s.scenario.seed);
      config.goals = {{x, y}};
      const system::TrueWorld truth(world.map, config.map.terrain, config.robot.footprint_radius);
      runtime::RealtimeOptions options;
      options.cancel = &s.cancel;
      runtime::RealtimeStats stats;
      const system::SimResult r = runtime::run_realtime(config, truth, s, s.clock, options, stats);
      status = system::to_string(r.status);
      reason = r.reason;
    } catch (const std::exception& e) {
      status = system::to_string(system::RunStatus::kInvalid);
      reason = e.what();
    }
    s.send(reactive::ReactiveOutput{}, 0.0);  // leave the robot standing
    std::function<void(const std::string&, const std::string&)> callback;
    {
      const std::lock_guard<std::mutex> lock(s.mutex);
      callback = s.finished_callback;
    }
    if (callback) callback(status, reason);
  });
  return true;
}

void Navigator::cancel() {
  impl_->stop_mission();
}

void Navigator::on_command(std::function<void(const Command&)> callback) {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->command_callback = std::move(callback);
}

void Navigator::on_finished(std::function<void(const std::string&, const std::string&)> callback) {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->finished_callback = std::move(callback);
}

PlanView Navigator::plan_view() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->view;
}

double Navigator::reactive_rate() const {
  return impl_->scenario.reactive.rate;
}
double Navigator::planner_rate() const {
  return impl_->scenario.system.planner_rate;
}

}  // namespace clfnav_ros
