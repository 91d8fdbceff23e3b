# robogan_cli_support: the terminals' error convention on CLI11 and their JSON text (robogan, robogan-train,
# robogan-kit), kept out of shared/, which depends on nothing beyond the C++ library.
add_library(robogan_cli_support INTERFACE)
target_include_directories(robogan_cli_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(robogan_cli_support INTERFACE CLI11::CLI11 nlohmann_json::nlohmann_json)
