# The offline trainer: physics and batch evaluation (sim/), and the robogan-train command (cli/).
add_library(robogan_sim
  sim/controller.cpp
  sim/simulation.cpp
  sim/evaluator.cpp
  sim/rank_correlation.cpp
)
target_include_directories(robogan_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robogan_sim PUBLIC robogan_shared PRIVATE PkgConfig::ODE)
robogan_warnings(robogan_sim)

add_executable(robogan-train cli/main.cpp cli/progress.cpp)
target_link_libraries(robogan-train PRIVATE robogan_sim robogan_shared_io CLI11::CLI11 nlohmann_json::nlohmann_json)
robogan_warnings(robogan-train)
