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

# The manual page, from `clfnav --help-all` (help2man), where help2man is found.
find_program(CLFNAV_HELP2MAN help2man)
if(CLFNAV_HELP2MAN AND NOT CLFNAV_SANITIZE)  # a sanitizer build would run a sanitized binary
  set(clfnav_man ${CMAKE_CURRENT_BINARY_DIR}/clfnav.1.gz)
  add_custom_command(OUTPUT ${clfnav_man}
    COMMAND ${CLFNAV_HELP2MAN} --no-info --no-discard-stderr --help-option=--help-all
            --name "anytime CLF reactive planning for legged robots"
            --output=${CMAKE_CURRENT_BINARY_DIR}/clfnav.1 $<TARGET_FILE:clfnav_cli>
    COMMAND gzip -9 -n -f ${CMAKE_CURRENT_BINARY_DIR}/clfnav.1
    DEPENDS clfnav_cli VERBATIM)
  add_custom_target(clfnav_man ALL DEPENDS ${clfnav_man})
  install(FILES ${clfnav_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
