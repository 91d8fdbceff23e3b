# The terminals' CLI11 error convention, then small single-purpose tools.
add_subdirectory(cli_support)
# robogan-kit needs SocketCAN (Linux).
if(ROBOGAN_HAVE_SOCKETCAN)
  add_executable(robogan-kit kit/robogan_kit.cpp)
  target_link_libraries(robogan-kit PRIVATE robogan_can robogan_shared CLI11::CLI11)
  robogan_warnings(robogan-kit)
endif()
