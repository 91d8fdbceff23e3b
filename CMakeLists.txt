cmake_minimum_required(VERSION 3.25)

# The model the runtime ships (installed as share/robogan/default.rgm, packaged in robogan-runtime).
# Checked first, before the compilers are even looked at: a tree or package without its model is
# refused at once, in one line naming the file.
set(ROBOGAN_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/models/default.rgm CACHE FILEPATH "model file shipped with the runtime")
if(NOT EXISTS ${ROBOGAN_MODEL} OR IS_DIRECTORY ${ROBOGAN_MODEL})
  message(FATAL_ERROR "ROBOGAN_MODEL=${ROBOGAN_MODEL}: no such model file; the runtime ships one (models/default.rgm, or -DROBOGAN_MODEL=FILE)")
endif()
file(READ ${ROBOGAN_MODEL} robogan_model_magic LIMIT 4 HEX)
if(NOT robogan_model_magic STREQUAL "5247414e")
  message(FATAL_ERROR "ROBOGAN_MODEL=${ROBOGAN_MODEL}: not a robogan model file (no RGAN header)")
endif()

project(robogan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The same answers on every target: no fused multiply-add where the source multiplies and then
# adds (GCC fuses them by default on aarch64, not on x86-64 or armhf), so a field computer ranks
# a query's designs, with the same probabilities and predicted J, as the workstation does.
add_compile_options(-ffp-contract=off)

set(ROBOGAN_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")
if(ROBOGAN_SANITIZE)
  add_compile_options(-fsanitize=${ROBOGAN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ROBOGAN_SANITIZE})
endif()

# Cross builds for the field computer (cmake/*-linux-gnu*.cmake toolchains, presets aarch64 and
# armhf) build only what runs there: the runtime, its terminal and their tests.
option(ROBOGAN_RUNTIME_ONLY "build only the field runtime, the robogan terminal and their tests (no ODE, Eigen, trainer)" OFF)

# Warnings fail the build in the presets (and so in CI); a plain configure only warns, so that a
# newer compiler's new warning does not stop someone building a release.
option(ROBOGAN_WERROR "treat the project's compiler warnings as errors" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(RoboganWarnings)

# Installation layout (GNUInstallDirs; libraries in Debian's multiarch directory, also for the
# cross builds). The terminal finds its shipped model relative to its own location,
# ROBOGAN_DATA_FROM_BIN (e.g. ../share/robogan), so an installed tree or package can move.
if(NOT DEFINED CMAKE_INSTALL_LIBDIR AND CMAKE_LIBRARY_ARCHITECTURE)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE})
endif()
include(GNUInstallDirs)
file(RELATIVE_PATH ROBOGAN_DATA_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/robogan)
# Where `robogan model install` puts models and `robogan design` looks first (FHS state
# directory; ROBOGAN_MODEL_DIR overrides it at run time).
set(ROBOGAN_SYSTEM_MODEL_DIR /var/lib/robogan/models CACHE PATH "installed models of a field computer")

if(NOT ROBOGAN_RUNTIME_ONLY)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode>=0.16)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo>=1.16)  # the experiment report's pictures
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(FlatBuffers REQUIRED)
find_package(Threads REQUIRED)

# Scale-out over MPI: AUTO builds the backend when CMake's FindMPI finds an MPI (Debian:
# libopenmpi-dev), ON requires it, OFF leaves it out; without it nothing else changes.
set(ROBOGAN_MPI AUTO CACHE STRING "MPI backend for robogan-train: AUTO, ON or OFF")
set_property(CACHE ROBOGAN_MPI PROPERTY STRINGS AUTO ON OFF)
set(ROBOGAN_HAVE_MPI OFF)
if(NOT ROBOGAN_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only; the C++ bindings are deprecated
  if(ROBOGAN_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
  if(MPI_FOUND)
    set(ROBOGAN_HAVE_MPI ON)
  endif()
endif()
message(STATUS "robogan: MPI backend ${ROBOGAN_HAVE_MPI} (ROBOGAN_MPI=${ROBOGAN_MPI})")

add_subdirectory(shared)
if(NOT ROBOGAN_RUNTIME_ONLY)
  add_subdirectory(trainer)
endif()
add_subdirectory(runtime)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  if(CMAKE_CROSSCOMPILING)
    # Debian's googletest package ships the sources: built here for the target.
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)
    target_compile_options(gtest PRIVATE -w)  # GCC 12's -Wrestrict false positives in gtest.cc
    if(NOT TARGET GTest::gtest_main)
      add_library(GTest::gtest_main ALIAS gtest_main)
    endif()
  else()
    find_package(GTest REQUIRED)
    find_package(benchmark REQUIRED)
  endif()
  add_subdirectory(tests)
endif()

include(RoboganInstall)    # cmake --install: programs, model, DBC, systemd unit, headers, find_package(robogan)
include(RoboganPackaging)  # cpack: robogan-runtime (every preset), robogan-trainer (release)
