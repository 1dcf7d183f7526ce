<?xml version="1.0"?>
<package format="2">
  <name>clfnav</name>
  <version>0.1.0</version>
  <description>clfnav: anytime CLF-RRT* reactive planning for bipedal and omnidirectional
    robots on rough terrain, as a move_base replacement (clfnav_node) and a simulated ALIP
    biped robot (clfnav_sim_node).</description>
  <maintainer email="clfnav@example.org">clfnav authors</maintainer>
  <license>none (no licence granted yet; see cmake/debian/copyright)</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>actionlib</depend>
  <depend>move_base_msgs</depend>
  <exec_depend>rviz</exec_depend>
</package>
