# Code used by both the trainer and the field runtime: designs, terrains, height maps.
# robogan_shared has no dependency beyond the C++ library; robogan_shared_io adds terrain
# files (JSON) and atomic file writes for the command-line front ends.
add_library(robogan_shared src/design.cpp src/terrain.cpp)
target_include_directories(robogan_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
robogan_warnings(robogan_shared)

add_library(robogan_shared_io src/terrain_file.cpp src/atomic_file.cpp)
target_link_libraries(robogan_shared_io PUBLIC robogan_shared PRIVATE nlohmann_json::nlohmann_json)
robogan_warnings(robogan_shared_io)
