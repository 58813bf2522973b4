# SPDX-License-Identifier: Apache-2.0
# Install rules, the exported CMake package and the Debian package (docs/deployment.md).
# Included from the top-level CMakeLists.txt after src/ and apps/, so every target exists.
#
#   cmake --install build/release --prefix /opt/velbench     # the install tree (relocatable)
#   cpack --config build/release/CPackConfig.cmake -G DEB    # velbench_<version>_<arch>.deb
#
# The install tree (GNUInstallDirs, relative to the prefix):
#   bin/velbench, bin/velbenchd
#   lib/libvelbench_*.a                     every library of src/ (no list to keep: see below)
#   include/velbench/                       headers, version.hpp, the generated LCM type headers
#   share/velbench/config/                  the shipped configuration tree (config/)
#   share/velbench/python/velbench/         the generated Python LCM types
#   share/velbench/scripts/                 lcm_subscriber_example.py, replay_report.py
#   lib/cmake/velbench/                     velbenchConfig.cmake, ...ConfigVersion, velbenchTargets
#   share/doc/velbench/                     deployment.md, daemon.md
# The Debian package adds, from the install component `system` (not part of `cmake --install`):
#   /etc/velbench/ (conffiles), /lib/systemd/system/velbenchd.service, /lib/udev/rules.d/...
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(VELBENCH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/velbench")
set(VELBENCH_INSTALL_CONFIG_DIR "${CMAKE_INSTALL_DATADIR}/velbench/config")

# --- Which libraries: every velbench_* library target created in src/ (one per folder), so a
# new folder's library is installed and exported without touching this file.
get_property(_velbench_src_targets DIRECTORY "${PROJECT_SOURCE_DIR}/src" PROPERTY BUILDSYSTEM_TARGETS)
set(VELBENCH_EXPORTED_TARGETS)
set(_velbench_libraries)
foreach(t IN LISTS _velbench_src_targets)
  get_target_property(_type ${t} TYPE)
  if(t MATCHES "^velbench_" AND _type MATCHES "^(STATIC|SHARED|INTERFACE)_LIBRARY$")
    list(APPEND _velbench_libraries ${t})
  endif()
endforeach()

# Usage requirements that name a folder of this tree (the source include/, the generated
# headers) hold for the build only; installed, the headers are under include/.
function(_velbench_install_interface target)
  foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(_dirs ${target} ${prop})
    if(NOT _dirs)
      continue()
    endif()
    set(_mapped)
    foreach(d IN LISTS _dirs)
      if(d MATCHES "^\\$<" OR NOT IS_ABSOLUTE "${d}")
        list(APPEND _mapped "${d}")
      else()
        list(APPEND _mapped "$<BUILD_INTERFACE:${d}>")
      endif()
    endforeach()
    if(prop STREQUAL "INTERFACE_INCLUDE_DIRECTORIES")
      list(APPEND _mapped "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
      list(REMOVE_DUPLICATES _mapped)
    endif()
    set_property(TARGET ${target} PROPERTY ${prop} "${_mapped}")
  endforeach()
endfunction()

# Exported as velbench::<folder> (velbench_loop -> velbench::loop). velbench_warnings comes
# along: the static libraries name it as a link-only dependency (its flags do not reach users).
foreach(t IN LISTS _velbench_libraries ITEMS velbench_warnings)
  _velbench_install_interface(${t})
  string(REGEX REPLACE "^velbench_" "" _export_name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${_export_name})
  list(APPEND VELBENCH_EXPORTED_TARGETS "velbench::${_export_name}")
endforeach()
list(REMOVE_ITEM VELBENCH_EXPORTED_TARGETS velbench::warnings)

# ConfigPath (src/io/config_path.cpp) finds an installed program's configuration from its own
# location: <prefix>/<bindir>/velbenchd -> <prefix>/<datadir>/velbench/config (and
# <prefix>/<sysconfdir>/velbench, /etc/velbench for the prefix /usr).
set_property(SOURCE io/config_path.cpp DIRECTORY "${PROJECT_SOURCE_DIR}/src" APPEND PROPERTY COMPILE_DEFINITIONS
             VELBENCH_INSTALL_BINDIR="${CMAKE_INSTALL_BINDIR}" VELBENCH_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}"
             VELBENCH_INSTALL_SYSCONFDIR="${CMAKE_INSTALL_SYSCONFDIR}")

# --- The install tree.
install(TARGETS velbench velbenchd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${_velbench_libraries} velbench_warnings EXPORT velbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/velbench" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${PROJECT_BINARY_DIR}/generated/velbench/version.hpp" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/velbench)
install(DIRECTORY "${PROJECT_BINARY_DIR}/lcmtypes/include/velbench" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/config/" DESTINATION ${VELBENCH_INSTALL_CONFIG_DIR})
# The generated Python LCM types (PYTHONPATH for subscribers) and the scripts the programs and
# the docs name: the example subscriber, the replay's HTML report (VELBENCH_SCRIPTS_DIR).
install(DIRECTORY "${PROJECT_BINARY_DIR}/lcmtypes/python/velbench" DESTINATION ${CMAKE_INSTALL_DATADIR}/velbench/python)
install(PROGRAMS "${PROJECT_SOURCE_DIR}/scripts/lcm_subscriber_example.py" "${PROJECT_SOURCE_DIR}/scripts/replay_report.py"
        DESTINATION ${CMAKE_INSTALL_DATADIR}/velbench/scripts)
install(FILES "${PROJECT_SOURCE_DIR}/docs/deployment.md" "${PROJECT_SOURCE_DIR}/docs/daemon.md"
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# --- The CMake package: find_package(velbench) against the install tree.
install(EXPORT velbenchTargets NAMESPACE velbench:: DESTINATION ${VELBENCH_INSTALL_CMAKEDIR})
string(REPLACE ";" " " VELBENCH_EXPORTED_TARGETS "${VELBENCH_EXPORTED_TARGETS}")
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/velbenchConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/cmake/velbenchConfig.cmake"
                              INSTALL_DESTINATION ${VELBENCH_INSTALL_CMAKEDIR}
                              PATH_VARS VELBENCH_INSTALL_CONFIG_DIR)
# 0.x: a minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/cmake/velbenchConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/cmake/velbenchConfig.cmake" "${PROJECT_BINARY_DIR}/cmake/velbenchConfigVersion.cmake"
        DESTINATION ${VELBENCH_INSTALL_CMAKEDIR})

# --- What only a system install has (component `system`, EXCLUDE_FROM_ALL: `cmake --install`
# into a prefix leaves /etc and /lib alone; the Debian package installs it, see CPack below).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/config/" DESTINATION /etc/velbench COMPONENT system EXCLUDE_FROM_ALL)
install(FILES "${PROJECT_SOURCE_DIR}/packaging/velbenchd.service" DESTINATION /lib/systemd/system
        COMPONENT system EXCLUDE_FROM_ALL)
install(FILES "${PROJECT_SOURCE_DIR}/packaging/60-velbench-cpu-dma-latency.rules" DESTINATION /lib/udev/rules.d
        COMPONENT system EXCLUDE_FROM_ALL)

# --- The Debian package: one package `velbench` (binaries, libraries, headers, CMake package,
# /usr/share/velbench/config, /etc/velbench, the unit), version from project().
# Every file under /etc/velbench is a conffile (dpkg keeps an operator's edits on upgrade).
file(GLOB_RECURSE _velbench_config_files RELATIVE "${PROJECT_SOURCE_DIR}/config" CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/config/*")
list(SORT _velbench_config_files)
list(TRANSFORM _velbench_config_files PREPEND "/etc/velbench/")
list(JOIN _velbench_config_files "\n" _velbench_conffiles)
file(WRITE "${PROJECT_BINARY_DIR}/packaging/conffiles" "${_velbench_conffiles}\n")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME velbench)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR velbench)
set(CPACK_PACKAGE_CONTACT "velbench maintainers <velbench@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "VEL test-bench controller: velbenchd real-time daemon, velbench CLI, libraries")
set(CPACK_PACKAGE_DESCRIPTION "The vehicle-in-the-loop bench daemon velbenchd (10 kHz closed loop, CAN in, LCM out) with its systemd unit and /etc/velbench configuration, the velbench command line tool, and the velbench libraries, headers and CMake package for a user's own HIL tests.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Run-time libraries from the binaries (dpkg-shlibdeps); adduser for postinst; the -dev packages
# that find_package(velbench) needs, recommended (the daemon alone does not need them).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libeigen3-dev, libsundials-dev, libyaml-cpp-dev, libceres-dev, liblcm-dev, pkg-config")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${PROJECT_BINARY_DIR}/packaging/conffiles;${PROJECT_SOURCE_DIR}/packaging/deb/postinst;${PROJECT_SOURCE_DIR}/packaging/deb/prerm;${PROJECT_SOURCE_DIR}/packaging/deb/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# Everything `cmake --install` installs, plus the `system` component.
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};velbench;ALL;/" "${PROJECT_BINARY_DIR};velbench;system;/")
include(CPack)
