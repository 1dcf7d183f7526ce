# The ROS 1 node (Debian's ros_comm). ROS message headers need C++17, so the
# node is its own C++17 target that sees clfnav only through the ROS-free
# navigator.hpp; navigator.cpp is C++20 like the rest of clfnav.
add_library(clfnav_ros_navigator STATIC navigator.cpp)
target_link_libraries(clfnav_ros_navigator PRIVATE clfnav::runtime clfnav::scenario)
clfnav_set_warnings(clfnav_ros_navigator)

add_executable(clfnav_node node.cpp)
set_target_properties(clfnav_node PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(clfnav_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(clfnav_node PRIVATE clfnav_ros_navigator ${catkin_LIBRARIES})
clfnav_set_warnings(clfnav_node)
install(TARGETS clfnav_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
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
endif()
