# The terminals' CLI11 error convention, then small single-purpose tools.
add_subdirectory(cli_support)
# robogan-kit needs SocketCAN (Linux).
if(ROBOGAN_HAVE_SOCKETCAN)
  add_executable(robogan-kit kit/main.cpp kit/kit.cpp kit/live_driver.cpp kit/log_driver.cpp)
  target_link_libraries(robogan-kit PRIVATE robogan_can robogan_shared robogan_shared_io robogan_cli_support nlohmann_json::nlohmann_json)
  robogan_warnings(robogan-kit)
endif()
