# Small single-purpose tools. robogan-kit needs SocketCAN (Linux).
if(ROBOGAN_HAVE_SOCKETCAN)
  add_executable(robogan-kit kit/robogan_kit.cpp)
  target_link_libraries(robogan-kit PRIVATE robogan_can robogan_shared CLI11::CLI11)
  robogan_warnings(robogan-kit)
endif()
