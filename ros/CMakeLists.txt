# The ROS 1 nodes (Debian's ros_comm): clfnav_node (move_base's place) and
# clfnav_sim_node (a scenario's simulated biped as a ROS robot). ROS message
# headers need C++17, so the nodes are C++17 targets that see clfnav only
# through the ROS-free navigator.hpp and sim_world.hpp, which are C++20 like
# the rest of clfnav.
add_library(clfnav_ros_navigator STATIC navigator.cpp sim_world.cpp)
target_link_libraries(clfnav_ros_navigator PRIVATE clfnav::runtime clfnav::scenario)
clfnav_set_warnings(clfnav_ros_navigator)

add_library(clfnav_ros_util STATIC ros_util.cpp)
set_target_properties(clfnav_ros_util PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(clfnav_ros_util SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(clfnav_ros_util PUBLIC clfnav_ros_navigator ${catkin_LIBRARIES})
clfnav_set_warnings(clfnav_ros_util)

foreach(node clfnav_node clfnav_sim_node)
  if(node STREQUAL "clfnav_node")
    add_executable(${node} node.cpp)
  else()
    add_executable(${node} sim_node.cpp)
  endif()
  set_target_properties(${node} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_link_libraries(${node} PRIVATE clfnav_ros_util)
  clfnav_set_warnings(${node})
endforeach()
install(TARGETS clfnav_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# A ROS package in the build tree (package.xml and links to the nodes), so
# that roslaunch finds pkg="clfnav": ROS_PACKAGE_PATH=<build>/ros/package.
set(clfnav_ros_package ${CMAKE_CURRENT_BINARY_DIR}/package/clfnav)
add_custom_target(clfnav_ros_package ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${clfnav_ros_package}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.xml
          ${clfnav_ros_package}/package.xml
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:clfnav_node>
          ${clfnav_ros_package}/clfnav_node
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:clfnav_sim_node>
          ${clfnav_ros_package}/clfnav_sim_node
  DEPENDS clfnav_node clfnav_sim_node ${CMAKE_CURRENT_SOURCE_DIR}/package.xml VERBATIM)
# Installed: the package's share folder (package.xml, launch files, RViz
# configuration) and the nodes where catkin_find looks (lib/clfnav, whatever
# the library folder).
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/clfnav)
install(DIRECTORY launch rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/clfnav)
install(TARGETS clfnav_sim_node RUNTIME DESTINATION lib/clfnav)
install(CODE "file(MAKE_DIRECTORY \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/clfnav)
  file(CREATE_LINK ../../${CMAKE_INSTALL_BINDIR}/clfnav_node
       \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/clfnav/clfnav_node SYMBOLIC)")

# Its manual page (written by hand: the node needs a roscore to print anything).
set(clfnav_node_man ${CMAKE_CURRENT_BINARY_DIR}/clfnav_node.1.gz)
add_custom_command(OUTPUT ${clfnav_node_man}
  COMMAND gzip -9 -n -c ${CMAKE_CURRENT_SOURCE_DIR}/clfnav_node.1 > ${clfnav_node_man}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/clfnav_node.1 VERBATIM)
add_custom_target(clfnav_node_man ALL DEPENDS ${clfnav_node_man})
install(FILES ${clfnav_node_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

if(CLFNAV_BUILD_TESTS)
  add_test(NAME ros_node_integration
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/ros_integration_test.sh $<TARGET_FILE:clfnav_node>
            ${CMAKE_CURRENT_SOURCE_DIR}/test ${CMAKE_CURRENT_BINARY_DIR}/ros_test)
  set_tests_properties(ros_node_integration PROPERTIES LABELS ros TIMEOUT 300 RUN_SERIAL ON)
  add_test(NAME ros_move_base
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/move_base_test.sh $<TARGET_FILE:clfnav_node>
            ${CMAKE_CURRENT_SOURCE_DIR}/test ${CMAKE_CURRENT_BINARY_DIR}/move_base_test)
  set_tests_properties(ros_move_base PROPERTIES LABELS ros TIMEOUT 450 RUN_SERIAL ON)
  add_test(NAME ros_sim_launch
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sim_launch_test.sh ${clfnav_ros_package}/..
            ${PROJECT_SOURCE_DIR} scenarios/indoor_cluttered_a.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/sim_launch_test)
  set_tests_properties(ros_sim_launch PROPERTIES LABELS ros TIMEOUT 450 RUN_SERIAL ON)
endif()
