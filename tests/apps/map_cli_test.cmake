# End-to-end checks of `clfnav map` and `clfnav schema`.
# Run with -DCLFNAV=<clfnav> -DWORK=<scratch> -DSOURCE=<repo> -DSHARED=<shared data>.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

# --info prints JSON with the documented fields.
expect_ok(map ${SOURCE}/scenarios/indoor_cluttered_a.yaml --info)
string(JSON width GET "${LAST_OUT}" width)
string(JSON resolution GET "${LAST_OUT}" resolution)
string(JSON obstacle GET "${LAST_OUT}" obstacle)
string(JSON free GET "${LAST_OUT}" free)
string(JSON kind GET "${LAST_OUT}" kind)
string(JSON layers LENGTH "${LAST_OUT}" layers)
if(NOT width EQUAL 600 OR NOT resolution EQUAL 0.05 OR obstacle LESS 1000 OR free LESS 100000
   OR NOT kind STREQUAL "scenario" OR layers LESS 5)
  message(FATAL_ERROR "unexpected --info: ${LAST_OUT}")
endif()

# Pictures of one layer and of all layers, with the local-map square.
expect_ok(map ${SOURCE}/scenarios/wave_field.yaml --png ${WORK}/wave.png --layer elevation --pose 5,10,0)
expect_ok(map ${SOURCE}/scenarios/glass_loop.yaml --png ${WORK}/glass.png)
foreach(f wave glass)
  if(NOT EXISTS ${WORK}/${f}.png)
    message(FATAL_ERROR "missing ${WORK}/${f}.png")
  endif()
endforeach()

# Real maps in every format the verb takes directly.
if(EXISTS ${SHARED}/ros_maps/turtlebot3_world.yaml)
  expect_ok(map ${SHARED}/ros_maps/turtlebot3_world.yaml --info)
  string(JSON w GET "${LAST_OUT}" width)
  string(JSON kind GET "${LAST_OUT}" kind)
  if(NOT w EQUAL 384 OR NOT kind STREQUAL "ros")
    message(FATAL_ERROR "turtlebot3 --info: ${LAST_OUT}")
  endif()
  expect_ok(map ${SHARED}/movingai/Berlin_0_256.map --resolution 0.2 --png ${WORK}/berlin.png --layer obstacle)
endif()
file(WRITE ${WORK}/h.csv "0,0.1,0.2\n0,0.1,nan\n")
expect_ok(map ${WORK}/h.csv --resolution 0.5 --info)
string(JSON unknown GET "${LAST_OUT}" unknown)
if(NOT unknown EQUAL 1)
  message(FATAL_ERROR "csv --info: ${LAST_OUT}")
endif()

# The schema verb prints the scenario reference.
expect_ok(schema)
string(FIND "${LAST_OUT}" "# Scenario files" found)
if(found EQUAL -1)
  message(FATAL_ERROR "schema output unexpected")
endif()

# Errors: one line, exit status 2.
expect_usage_error("nowhere.yaml" map ${WORK}/nowhere.yaml --info)
expect_usage_error("--layer: 'height'" map ${SOURCE}/scenarios/wave_field.yaml --png ${WORK}/x.png --layer height)
expect_usage_error("--png or --info" map ${SOURCE}/scenarios/wave_field.yaml)
file(WRITE ${WORK}/bad.yaml "world:\n  generator: wave_field\nclf:\n  alpha: -3\n")
expect_usage_error("bad.yaml:4: clf.alpha" map ${WORK}/bad.yaml --info)
file(WRITE ${WORK}/bad.map "type octile\nheight 2\nwidth 2\nmap\n..\n")
expect_usage_error("bad.map: expected 2 map rows" map ${WORK}/bad.map --info)
expect_usage_error("--resolution" map ${WORK}/h.csv --info --resolution -1)
message(STATUS "map CLI checks passed")

# The global layer's cost-to-go on a whole map, for the scenario's goal or --goal.
expect_ok(map ${SOURCE}/scenarios/real_berlin_u_pocket.yaml --layer obstacle --field
          --png ${WORK}/field.png)
if(NOT EXISTS ${WORK}/field.png)
  message(FATAL_ERROR "map --field wrote no picture")
endif()
expect_ok(map ${SHARED}/ros_maps/turtlebot3_world.yaml --layer cost --field --goal 1.8,0.5
          --footprint 0.12 --png ${WORK}/field_ros.png)
expect_usage_error("--field: needs --png" map ${SOURCE}/scenarios/wave_field.yaml --info --field)
expect_usage_error("--field: give --goal" map ${SHARED}/ros_maps/turtlebot3_world.yaml --field
                   --png ${WORK}/nogoal.png)
expect_usage_error("--goal: (500, 500) lies outside" map ${SHARED}/ros_maps/turtlebot3_world.yaml
                   --field --goal 500,500 --png ${WORK}/outside.png)
expect_usage_error("--footprint: '3' is invalid" map ${SHARED}/ros_maps/turtlebot3_world.yaml
                   --field --goal 1,0 --footprint 3 --png ${WORK}/fp.png)
