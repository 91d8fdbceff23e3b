# robogan: the field runtime's command line (inventory here; design comes with the runtime issue).
add_executable(robogan main.cpp inventory_cmd.cpp)
target_link_libraries(robogan PRIVATE robogan_can robogan_shared CLI11::CLI11 nlohmann_json::nlohmann_json)
robogan_warnings(robogan)
