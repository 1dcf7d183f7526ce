find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_executable(clfnav_cli
  clfnav/main.cpp
  clfnav/link_commands.cpp
  clfnav/animate.cpp
  clfnav/cli_util.cpp
  clfnav/steer_command.cpp
  clfnav/map_command.cpp
  clfnav/map_render.cpp
  clfnav/plan_command.cpp
  clfnav/simulate_command.cpp
  clfnav/scenario_options.cpp
  clfnav/suite_command.cpp
  clfnav/progress.cpp)
set_target_properties(clfnav_cli PROPERTIES OUTPUT_NAME clfnav)
target_include_directories(clfnav_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clfnav_cli PRIVATE clfnav::clfnav CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
clfnav_set_warnings(clfnav_cli)
install(TARGETS clfnav_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
