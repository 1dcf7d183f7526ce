# A real SLAM occupancy map (ROS map_server format) from the turtlebot3 repository.
name: turtlebot3_world
world:
  file: ../../shared/data/ros_maps/turtlebot3_world.yaml
start: [-2.0, -0.5, 0.0]
goal: [1.8, 0.5]
map: {side: 6}
robot: {footprint_radius: 0.12}
seed: 41
