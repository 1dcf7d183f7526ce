// C++20 side of the ROS node: clfnav's real-time runner behind the ROS-free
// Navigator interface (ros/navigator.hpp).
#include "navigator.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <clfnav/global/cost_to_go.hpp>
#include <clfnav/runtime/realtime.hpp>
#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/global_layer.hpp>

namespace clfnav_ros {

using namespace clfnav;

namespace {

Occupancy occupancy_of(const map::GridGeometry& g) {
  Occupancy o;
  o.resolution = g.resolution;
  o.origin_x = g.origin.x;
  o.origin_y = g.origin.y;
  o.width = g.width;
  o.height = g.height;
  o.data.assign(g.cell_count(), -1);
  return o;
}

/// The local map's classes and traversability cost as occupancy values.
Occupancy local_occupancy(const map::LocalMap& local, double blocked_cost) {
  if (local.empty()) return {};
  Occupancy o = occupancy_of(local.geometry());
  const auto classes = local.classes();
  const auto cost = local.cost();
  for (std::size_t i = 0; i < o.data.size(); ++i) {
    switch (classes[i]) {
      case map::CellClass::kFree:
        o.data[i] = static_cast<std::int8_t>(std::clamp(
            std::lround(99.0 * static_cast<double>(cost[i]) / std::max(blocked_cost, 1e-9)), 0L,
            99L));
        break;
      case map::CellClass::kUnknown:
        o.data[i] = -1;
        break;
      default:
        o.data[i] = 100;
    }
  }
  return o;
}

/// The cost-to-go as occupancy values (0 .. 99 for 0 .. the largest finite value).
Occupancy field_occupancy(const global::CostToGoField& field) {
  Occupancy o = occupancy_of(field.geometry());
  const auto values = field.values();
  double largest = 0.0;
  for (const double v : values)
    if (std::isfinite(v)) largest = std::max(largest, v);
  for (std::size_t i = 0; i < o.data.size(); ++i) {
    if (!field.passable(i))
      o.data[i] = 100;
    else if (std::isfinite(values[i]))
      o.data[i] = static_cast<std::int8_t>(
          largest > 0.0 ? std::clamp(std::lround(99.0 * values[i] / largest), 0L, 99L) : 0L);
  }
  return o;
}

}  // namespace

struct Navigator::Impl final : runtime::RobotLink {
  scenario::Scenario scenario;
  mutable std::mutex mutex;  ///< guards everything below but the mission thread.
  std::optional<map::GridMap> map;
  std::optional<std::pair<Pose2, std::chrono::steady_clock::time_point>> pose;
  std::function<void(const Command&)> command_callback;
  std::function<void(std::uint64_t, const std::string&, const std::string&)> finished_callback;
  PlanView view;
  std::optional<std::chrono::steady_clock::time_point> cost_to_go_drawn;
  std::uint64_t field_revision_drawn{0};  ///< the field revision last drawn (this mission).
  std::uint64_t missions{0};              ///< missions started.
  double blocked_cost{10.0};              ///< the terrain's, for the local map's colours.
  runtime::RunClock clock;                ///< the running mission's clock.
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
  void cycle(const system::CycleRecord& record, const std::shared_ptr<const planning::Plan>& plan,
             const system::PlanningCycle& planning) override {
    // Drawn outside the lock (the planning thread's own state), stored under it.
    std::vector<std::array<double, 2>> segments;
    for (const auto& edge : system::tree_edges(planning.planner().tree())) {
      for (std::size_t i = 1; i < edge.size(); ++i) {
        segments.push_back({edge[i - 1].x, edge[i - 1].y});
        segments.push_back({edge[i].x, edge[i].y});
      }
    }
    Occupancy local = local_occupancy(planning.local_map(), blocked_cost);
    std::vector<std::array<double, 2>> global_path;
    std::optional<Occupancy> field;
    std::uint64_t revision = 0;
    if (const system::GlobalLayer* global = planning.global()) {
      const global::CostToGoField& f = global->field();
      for (const Vec2& p : f.path_from(record.pose.position(), 20000))
        global_path.push_back({p.x, p.y});
      revision = f.revision();
      const auto now = std::chrono::steady_clock::now();
      bool due = false;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        due = f.valid() && revision != field_revision_drawn &&
              (!cost_to_go_drawn || now - *cost_to_go_drawn >= std::chrono::seconds(1));
        if (due) cost_to_go_drawn = now;
      }
      if (due) field = field_occupancy(f);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    view.status = std::string(planning::to_string(record.status));
    ++view.cycle;
    if (plan) {
      view.trajectory.clear();
      view.wayposes.clear();
      for (const Pose2& p : plan->trajectory) view.trajectory.push_back({p.x, p.y, p.theta});
      for (const Pose2& p : plan->wayposes) view.wayposes.push_back({p.x, p.y, p.theta});
    }
    view.tree_segments = std::move(segments);
    view.local_map = std::move(local);
    view.global_path = std::move(global_path);
    if (field) {
      view.cost_to_go = std::move(*field);
      field_revision_drawn = revision;
      ++view.cost_to_go_revision;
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

void Navigator::set_pose(const Pose& pose, double age) {
  const Pose2 p{pose.x, pose.y, pose.yaw};
  // Never act on a non-finite pose: the last one goes stale instead.
  if (!p.is_finite() || !std::isfinite(age)) return;
  const auto measured = std::chrono::steady_clock::now() -
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(std::max(age, 0.0)));
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->pose = std::make_pair(p, measured);
}

bool Navigator::pose(Pose& pose, double& age) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  if (!impl_->pose) return false;
  const Pose2& p = impl_->pose->first;
  pose = {p.x, p.y, 0.0, p.theta};
  age =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->pose->second).count();
  return true;
}

std::uint64_t Navigator::set_goal(double x, double y, std::string& why) {
  impl_->stop_mission();
  std::optional<Pose2> start;
  std::uint64_t id = 0;
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->map) {
      why = "no map yet";
      return 0;
    }
    if (!impl_->pose) {
      why = "no pose yet";
      return 0;
    }
    if (!std::isfinite(x) || !std::isfinite(y)) {
      why = "goal is not finite";
      return 0;
    }
    start = impl_->pose->first;
    // A new mission's view; the counters go on, so that a change is never missed.
    PlanView fresh;
    fresh.cycle = impl_->view.cycle;
    fresh.cost_to_go_revision = impl_->view.cost_to_go_revision;
    impl_->view = std::move(fresh);
    impl_->cost_to_go_drawn.reset();
    impl_->field_revision_drawn = 0;
    impl_->blocked_cost = impl_->scenario.map.terrain.blocked_cost;
    id = ++impl_->missions;
  }
  impl_->clock = runtime::RunClock();
  impl_->mission = std::jthread([this, id, x, y, start = *start] {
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
    std::function<void(std::uint64_t, const std::string&, const std::string&)> callback;
    {
      const std::lock_guard<std::mutex> lock(s.mutex);
      callback = s.finished_callback;
    }
    if (callback) callback(id, status, reason);
  });
  return id;
}

void Navigator::cancel() {
  impl_->stop_mission();
}

void Navigator::on_command(std::function<void(const Command&)> callback) {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->command_callback = std::move(callback);
}

void Navigator::on_finished(
    std::function<void(std::uint64_t, const std::string&, const std::string&)> callback) {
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
