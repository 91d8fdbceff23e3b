# robogan_can: the module protocol on CAN (robogan.dbc, PROTOCOL.md): codec, inventory tracker,
# candump -L log lines, and the SocketCAN transport where linux/can.h exists. C++17 without
# exceptions, RTTI or heap, like the rest of the field runtime (the can_no_heap test checks the
# library's undefined symbols).
include(CheckIncludeFileCXX)
check_include_file_cxx(linux/can/raw.h ROBOGAN_HAVE_SOCKETCAN)

add_library(robogan_can src/protocol.cpp src/tracker.cpp src/candump_log.cpp)
if(ROBOGAN_HAVE_SOCKETCAN)
  target_sources(robogan_can PRIVATE src/socketcan.cpp)
  target_compile_definitions(robogan_can PUBLIC ROBOGAN_HAVE_SOCKETCAN=1)
else()
  message(STATUS "linux/can/raw.h not found: robogan_can without the SocketCAN transport")
  target_compile_definitions(robogan_can PUBLIC ROBOGAN_HAVE_SOCKETCAN=0)
endif()
set_target_properties(robogan_can PROPERTIES CXX_STANDARD 17)
target_compile_options(robogan_can PRIVATE -fno-exceptions -fno-rtti)
target_include_directories(robogan_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# limits.hpp (ModuleLimits from live counts) needs shared/'s headers.
target_link_libraries(robogan_can PUBLIC robogan_shared)
robogan_warnings(robogan_can)
