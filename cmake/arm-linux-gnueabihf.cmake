# Cross toolchain for 32-bit ARM (hard-float) Linux field computers (Debian
# g++-arm-linux-gnueabihf); tests run under qemu-user. Used by the armhf preset.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(ROBOGAN_TRIPLE arm-linux-gnueabihf)
include(${CMAKE_CURRENT_LIST_DIR}/cross-common.cmake)
