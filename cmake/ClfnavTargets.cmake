# Helpers shared by every clfnav target.

# Warnings for our own code; -Werror unless CLFNAV_WERROR is OFF.
function(clfnav_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast
    -Woverloaded-virtual -Wformat=2)
  if(CLFNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# clfnav_add_module(name [DEPENDS targets...] [PRIVATE_DEPENDS targets...])
# Builds src/<name>/*.cpp into the library clfnav_<name> (alias
# clfnav::<name>) whose public headers live in include/clfnav/<name>/.
function(clfnav_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  set(target clfnav_${name})
  add_library(${target} STATIC ${sources})
  add_library(clfnav::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name}
    POSITION_INDEPENDENT_CODE ON OUTPUT_NAME clfnav_${name})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(ARG_DEPENDS)
    target_link_libraries(${target} PUBLIC ${ARG_DEPENDS})
  endif()
  if(ARG_PRIVATE_DEPENDS)
    target_link_libraries(${target} PRIVATE ${ARG_PRIVATE_DEPENDS})
  endif()
  clfnav_set_warnings(${target})
  # Value-safe under IEEE 754 (no reassociation, no contraction): the library
  # never reads errno after a math function nor traps on a floating-point
  # exception, and without these GCC keeps the grid loops that select on NaN
  # or take a square root scalar (docs/benchmarks.md, local map).
  target_compile_options(${target} PRIVATE -fno-math-errno -fno-trapping-math)
  install(TARGETS ${target} EXPORT clfnavTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
