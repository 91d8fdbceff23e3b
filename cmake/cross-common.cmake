# Shared by the cross toolchain files: ROBOGAN_TRIPLE names Debian's cross compiler and its
# sysroot /usr/TRIPLE; target programs (tests, test discovery) run through qemu-user.
set(CMAKE_C_COMPILER ${ROBOGAN_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${ROBOGAN_TRIPLE}-g++)
set(CMAKE_FIND_ROOT_PATH /usr/${ROBOGAN_TRIPLE})
# Host programs (flatc) from the build machine; libraries only from the target's sysroot;
# headers and CMake package files also from the host (header-only, architecture-independent).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  set(ROBOGAN_QEMU qemu-arm)
  # GCC's notes that std containers pass iterators differently than GCC < 7.1 did (an ABI
  # remark about old compilers, not a problem in this code).
  set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
else()
  set(ROBOGAN_QEMU qemu-${CMAKE_SYSTEM_PROCESSOR})
endif()
set(CMAKE_CROSSCOMPILING_EMULATOR ${ROBOGAN_QEMU};-L;/usr/${ROBOGAN_TRIPLE})
# FlatBuffers' package file lives in the build machine's multiarch directory; only its headers
# and flatc are used (robogan_model_format links no FlatBuffers library).
set(FlatBuffers_DIR /usr/lib/${CMAKE_HOST_SYSTEM_PROCESSOR}-linux-gnu/cmake/flatbuffers CACHE PATH "")
