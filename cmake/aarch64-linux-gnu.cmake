# Cross toolchain for 64-bit ARM Linux field computers (Debian g++-aarch64-linux-gnu); tests run
# under qemu-user. Used by the aarch64 preset with ROBOGAN_RUNTIME_ONLY.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(ROBOGAN_TRIPLE aarch64-linux-gnu)
include(${CMAKE_CURRENT_LIST_DIR}/cross-common.cmake)
