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
