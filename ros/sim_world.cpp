// C++20 side of the simulation node: a scenario's world and ALIP biped
// behind the ROS-free SimWorld interface (ros/sim_world.hpp).
#include "sim_world.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <clfnav/map/local_map.hpp>
#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/simulated_biped.hpp>

namespace clfnav_ros {

using namespace clfnav;

struct SimWorld::Impl {
  scenario::Scenario scenario;
  std::optional<scenario::LoadedWorld> world;  ///< set by the constructor.
  system::SimConfig config;
  std::unique_ptr<system::TrueWorld> truth;
  std::unique_ptr<system::SimulatedBiped> biped;
  Grid grid;
  Pose2 last_pose;
  double next_sample{0.0};
};

namespace {

Pose to_pose(const Pose2& p) {
  return {p.x, p.y, 0.0, p.theta};
}

}  // namespace

SimWorld::SimWorld(const std::string& scenario,
                   const std::vector<std::pair<std::string, std::string>>& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  try {
    if (scenario.empty()) throw std::invalid_argument("~scenario is not set");
    s.scenario = scenario::load_scenario(scenario);
    for (const auto& [key, value] : params) scenario::apply_override(s.scenario, key, value);
    s.world.emplace(scenario::load_world(s.scenario));
    s.config = scenario::make_sim_config(s.scenario, *s.world, s.scenario.seed);
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
  const map::GridMap& world = s.world->map;
  s.truth = std::make_unique<system::TrueWorld>(world, s.config.map.terrain,
                                                s.config.robot.footprint_radius);
  s.biped = std::make_unique<system::SimulatedBiped>(s.config, *s.truth);
  s.last_pose = s.config.start;

  const map::GridGeometry& g = world.geometry();
  s.grid.resolution = g.resolution;
  s.grid.origin_x = g.origin.x;
  s.grid.origin_y = g.origin.y;
  s.grid.width = g.width;
  s.grid.height = g.height;
  const auto elevation = world.layer(world.layer_id(map::layers::kElevation));
  s.grid.elevation.assign(elevation.begin(), elevation.end());
  map::GridMap classified = world;
  map::compute_derived_layers(classified, s.config.map.terrain);
  const auto classes = classified.layer(classified.layer_id(map::layers::kClass));
  s.grid.obstacle.resize(classes.size());
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const auto c = static_cast<map::CellClass>(static_cast<int>(classes[i]));
    s.grid.obstacle[i] = c == map::CellClass::kFree      ? 0.0f
                         : c == map::CellClass::kUnknown ? std::numeric_limits<float>::quiet_NaN()
                                                         : 1.0f;
  }
}

SimWorld::~SimWorld() = default;

const Grid& SimWorld::map() const {
  return impl_->grid;
}

Pose SimWorld::start() const {
  return to_pose(impl_->config.start);
}

std::vector<std::array<double, 2>> SimWorld::goals() const {
  std::vector<std::array<double, 2>> out;
  for (const Vec2& g : impl_->config.goals) out.push_back({g.x, g.y});
  return out;
}

Pose SimWorld::walk(double t, const Command& command) {
  Impl& s = *impl_;
  BodyCommand c{command.v_x, command.v_y, command.yaw_rate};
  if (!c.is_finite()) c = BodyCommand{};  // a non-finite command is a stop
  s.last_pose = s.biped->walk(t, c);
  s.biped->measure(s.last_pose);
  if (t >= s.next_sample) {
    s.next_sample = t + 1.0 / 30.0;
    s.biped->sample(
        t, s.last_pose,
        Vec2{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()});
  }
  return to_pose(s.last_pose);
}

Pose SimWorld::estimate(const Pose& true_pose) {
  return to_pose(impl_->biped->estimate({true_pose.x, true_pose.y, true_pose.yaw}));
}

double SimWorld::clearance() const {
  return impl_->truth->clearance(impl_->last_pose.position());
}

std::string SimWorld::summary() const {
  system::SimResult r;
  impl_->biped->write(r);
  std::ostringstream out;
  out.precision(3);
  out << "walked " << r.distance_travelled << " m, " << r.collisions
      << " collisions, smallest clearance " << r.min_clearance << " m";
  return out.str();
}

}  // namespace clfnav_ros
