add_executable(probe probe.cpp)
target_link_libraries(probe robogan_sim)
