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
target_sources(robogan_can PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/robogan/can/candump_log.hpp include/robogan/can/frame.hpp include/robogan/can/limits.hpp
  include/robogan/can/protocol.hpp include/robogan/can/socketcan.hpp include/robogan/can/tracker.hpp)
target_compile_features(robogan_can PUBLIC cxx_std_17)
set_target_properties(robogan_can PROPERTIES EXPORT_NAME can)  # robogan::can (cmake/RoboganInstall.cmake)
# limits.hpp (ModuleLimits from live counts) needs shared/'s headers.
target_link_libraries(robogan_can PUBLIC robogan_shared)
robogan_warnings(robogan_can)
