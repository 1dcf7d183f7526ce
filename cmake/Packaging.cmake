# The Debian package (CPack's DEB generator): `cmake --build BUILD --target
# package`, or scripts/package.sh. It holds what `cmake --install` installs:
# the clfnav CLI, the static libraries with their headers and CMake package
# (find_package(clfnav)), the Python module and the ROS node where they were
# built, the example scenarios on synthetic worlds and the docs.

# Example scenarios: those whose files all lie in scenarios/ (the real-map
# ones read ../shared/data, which is not ours to ship).
set(CLFNAV_SCENARIO_DIR ${CMAKE_INSTALL_DATADIR}/clfnav/scenarios)
file(GLOB clfnav_scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(scenario ${clfnav_scenarios})
  file(STRINGS ${scenario} outside REGEX "^[ ]*(file|scen):[ ]*\\.\\./")
  if(NOT outside)
    install(FILES ${scenario} DESTINATION ${CLFNAV_SCENARIO_DIR})
  endif()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/maps DESTINATION ${CLFNAV_SCENARIO_DIR})

# The maintainer: by default the author of the commit built (the project's
# own identity), else a placeholder on a reserved domain (RFC 2606); set
# CLFNAV_PACKAGE_CONTACT to yours.
set(clfnav_contact "clfnav authors <clfnav@example.org>")
find_program(CLFNAV_GIT git)
if(CLFNAV_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${CLFNAV_GIT} -c safe.directory=${PROJECT_SOURCE_DIR} -C ${PROJECT_SOURCE_DIR}
                          log -1 "--format=%an <%ae>"
                  OUTPUT_VARIABLE git_contact OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0 AND git_contact MATCHES "^[^<>]+ <[^<>@ ]+@[^<>@ ]+\\.[^<>@ ]+>$")
    set(clfnav_contact "${git_contact}")
  endif()
endif()
set(CLFNAV_PACKAGE_CONTACT "${clfnav_contact}" CACHE STRING
    "The Debian package's maintainer, \"NAME <EMAIL>\"")

# Docs, where Debian keeps them, with its copyright file.
set(CLFNAV_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/clfnav)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/cmake/debian/copyright
        DESTINATION ${CLFNAV_DOC_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CLFNAV_DOC_DIR}/docs
        PATTERN "results" EXCLUDE)
# Debian wants a compressed changelog in every package's doc folder (a native
# package: changelog.gz).
set(clfnav_changelog ${CMAKE_CURRENT_BINARY_DIR}/debian/changelog)
# Dated now, or at SOURCE_DATE_EPOCH for a reproducible package.
string(TIMESTAMP clfnav_changelog_date "%a, %d %b %Y %H:%M:%S +0000" UTC)
file(WRITE ${clfnav_changelog}
"clfnav (${PROJECT_VERSION}) unstable; urgency=medium

  * Package built from the clfnav source tree (CPack).

 -- ${CLFNAV_PACKAGE_CONTACT}  ${clfnav_changelog_date}
")
add_custom_command(OUTPUT ${clfnav_changelog}.gz
  COMMAND gzip -9 -n -c ${clfnav_changelog} > ${clfnav_changelog}.gz
  DEPENDS ${clfnav_changelog} VERBATIM)
add_custom_target(clfnav_changelog ALL DEPENDS ${clfnav_changelog}.gz)
install(FILES ${clfnav_changelog}.gz DESTINATION ${CLFNAV_DOC_DIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME clfnav)
set(CPACK_PACKAGE_VENDOR "clfnav authors")
set(CPACK_PACKAGE_CONTACT "${CLFNAV_PACKAGE_CONTACT}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "anytime CLF reactive planning for legged robots")
# The long description; CPack puts the summary above it and indents it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
"clfnav plans and walks bipedal and other omnidirectional robots through
clutter and over undulating ground: an omnidirectional control Lyapunov
function and its feedback law, an anytime CLF-RRT* with traversability
costs, a robot-centric multi-layer local map, a mission state machine, a
global layer for real maps and a 300 Hz reactive loop.

The package holds the clfnav command-line tool, the static libraries with
their headers and CMake package, the Python module and the ROS node where
they were built, example scenarios and the documentation.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Runtime libraries from the binaries (dpkg-shlibdeps); what find_package(clfnav)
# needs to link a consumer, recommended.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "cmake, pkg-config, libyaml-cpp-dev, libpng-dev, libcairo2-dev, libsodium-dev, libeigen3-dev, ffmpeg")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
# The Python module is for the interpreter it was built against, and returns numpy arrays.
if(CLFNAV_PYTHON_ENABLED)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "python3 (>= ${CLFNAV_PYTHON_VERSION}), python3 (<< ${CLFNAV_PYTHON_VERSION}.99), python3-numpy")
endif()
# Files installed 0644 and folders 0755, whatever the umask of the build.
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(CPACK_STRIP_FILES ON)
include(CPack)
