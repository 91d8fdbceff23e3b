# cpack: Debian packages of the installed components (cmake/RoboganInstall.cmake), in
# BUILD_DIR/packages (tools/package-test.sh builds and checks them):
#   robogan-runtime  robogan, robogan-kit, the shipped model, the DBC file, the systemd unit
#                    robogan-inventory@.service, the runtime's headers, libraries and CMake
#                    package; for the architecture of the build (amd64 release, arm64 and armhf
#                    from the aarch64 and armhf presets)
#   robogan-trainer  robogan-train (release builds only)
# Native builds take the dependencies from dpkg-shlibdeps; cross builds, which have no foreign
# architecture's libraries registered with dpkg, state the runtime's three (C, C++ and GCC
# runtime libraries; tools/package-test.sh checks them against the binaries' symbol versions).
set(robogan_deb_arch_aarch64 arm64)
set(robogan_deb_arch_arm armhf)
set(robogan_deb_arch_x86_64 amd64)
set(robogan_deb_arch ${robogan_deb_arch_${CMAKE_SYSTEM_PROCESSOR}})
if(NOT robogan_deb_arch)
  message(STATUS "robogan: no Debian architecture for ${CMAKE_SYSTEM_PROCESSOR}; cpack left unconfigured")
  return()
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME robogan)
set(CPACK_PACKAGE_VENDOR robogan)
set(CPACK_PACKAGE_CONTACT "robogan maintainers <robogan@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/packages)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${robogan_deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION science)

set(CPACK_COMPONENTS_ALL runtime)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME robogan-runtime)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "robogan field runtime: modular robot designs for a terrain
robogan designs a modular robot for a terrain within the modules on hand, from a trained
generator model (the shipped one is /usr/share/robogan/default.rgm), and keeps the module
inventory heard on the robot's CAN bus (robogan inventory, the systemd unit
robogan-inventory@IFACE.service, robogan-kit). Also the runtime's C++ library and headers
(find_package(robogan): robogan::runtime, robogan::can).")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "can-utils")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/cmake/deb/postinst ${PROJECT_SOURCE_DIR}/cmake/deb/prerm ${PROJECT_SOURCE_DIR}/cmake/deb/postrm)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)

if(TARGET robogan-train)
  list(APPEND CPACK_COMPONENTS_ALL trainer)
  set(CPACK_DEBIAN_TRAINER_PACKAGE_NAME robogan-trainer)
  set(CPACK_COMPONENT_TRAINER_DESCRIPTION "robogan offline trainer: simulation and RoboGAN training
robogan-train simulates modular robot designs on block terrains with ODE, trains the
RoboGAN generator, exports model files for robogan-runtime, writes URDF files of designs and
renders episodes.")
  set(CPACK_DEBIAN_TRAINER_PACKAGE_SUGGESTS "robogan-runtime, liburdfdom-tools, openmpi-bin")
endif()

if(CMAKE_CROSSCOMPILING)
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "libc6 (>= 2.34), libgcc-s1 (>= 3.0), libstdc++6 (>= 11)")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()

include(CPack)
