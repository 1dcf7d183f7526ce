# libFuzzer targets for every parser (clang only): configure with
# -DCMAKE_CXX_COMPILER=clang++ -DCLFNAV_BUILD_FUZZERS=ON, then run e.g.
# build/fuzz/fuzz_pgm -max_total_time=60 fuzz/corpus/pgm
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CLFNAV_BUILD_FUZZERS needs clang (libFuzzer)")
endif()

# libFuzzer and the sanitizers of the build (CLFNAV_SANITIZE; scripts/fuzz.sh
# uses address,undefined, and undefined alone for its --fast campaigns).
if(CLFNAV_SANITIZE)
  set(CLFNAV_FUZZ_SANITIZE "fuzzer,${CLFNAV_SANITIZE}")
else()
  set(CLFNAV_FUZZ_SANITIZE "fuzzer")
endif()
foreach(name pgm png ros_yaml movingai_map movingai_scen csv scenario)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE clfnav::io clfnav::scenario)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=${CLFNAV_FUZZ_SANITIZE})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=${CLFNAV_FUZZ_SANITIZE})
  clfnav_set_warnings(fuzz_${name})
endforeach()
add_executable(fuzz_wire fuzz_wire.cpp)
target_link_libraries(fuzz_wire PRIVATE clfnav::link)
target_compile_options(fuzz_wire PRIVATE -fsanitize=${CLFNAV_FUZZ_SANITIZE})
target_link_options(fuzz_wire PRIVATE -fsanitize=${CLFNAV_FUZZ_SANITIZE})
clfnav_set_warnings(fuzz_wire)
