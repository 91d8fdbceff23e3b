# The field runtime: allocation-free model loading and constrained design sampling.
# robogan_runtime depends only on FlatBuffers (headers and the generated schema) and header-only
# parts of shared/; it is C++17 without exceptions or RTTI, for small ARM Linux computers.
add_library(robogan_runtime
  src/status.cpp
  src/model.cpp
  src/model_file.cpp
  src/sampler.cpp
)
target_include_directories(robogan_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(robogan_runtime PUBLIC robogan_model_format)
set_target_properties(robogan_runtime PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_options(robogan_runtime PRIVATE -fno-exceptions -fno-rtti)
robogan_warnings(robogan_runtime)

# robogan: the field terminal (start-up may allocate and throw; the queries do neither).
# One file per command group, see cli/commands.hpp.
add_executable(robogan
  cli/main.cpp
  cli/model_store.cpp
  cli/design_cmd.cpp
  cli/model_cmd.cpp
)
target_link_libraries(robogan PRIVATE robogan_runtime robogan_shared_io CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(robogan PRIVATE ROBOGAN_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/default.rgm")
robogan_warnings(robogan)
