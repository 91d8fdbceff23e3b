# Code used by both the trainer and the field runtime: designs, terrains, height maps.
# robogan_shared has no dependency beyond the C++ library; robogan_shared_io adds terrain
# files (JSON) and atomic file writes for the command-line front ends.
add_library(robogan_shared src/design.cpp src/module_limits.cpp src/terrain.cpp)
target_sources(robogan_shared PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/robogan/design.hpp include/robogan/hardware.hpp include/robogan/module_limits.hpp
  include/robogan/random.hpp include/robogan/terrain.hpp)
target_compile_features(robogan_shared PUBLIC cxx_std_17)
set_target_properties(robogan_shared PROPERTIES EXPORT_NAME shared)  # robogan::shared (cmake/RoboganInstall.cmake)
robogan_warnings(robogan_shared)

add_library(robogan_shared_io src/terrain_file.cpp src/atomic_file.cpp src/dir_lock.cpp)
target_link_libraries(robogan_shared_io PUBLIC robogan_shared PRIVATE nlohmann_json::nlohmann_json)
robogan_warnings(robogan_shared_io)

# The model file schema, compiled by flatc into robogan_model_generated.h. robogan_model_format
# carries that header, the container header (model_format.hpp) and FlatBuffers; the trainer's
# exporter and the runtime's loader both link it.
set(ROBOGAN_SCHEMA_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/robogan)
add_custom_command(
  OUTPUT ${ROBOGAN_SCHEMA_OUT}/robogan_model_generated.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ROBOGAN_SCHEMA_OUT}
  COMMAND flatbuffers::flatc --cpp --scoped-enums -o ${ROBOGAN_SCHEMA_OUT} ${CMAKE_CURRENT_SOURCE_DIR}/schema/robogan_model.fbs
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schema/robogan_model.fbs flatbuffers::flatc
  COMMENT "flatc robogan_model.fbs"
  VERBATIM)
add_custom_target(robogan_model_schema DEPENDS ${ROBOGAN_SCHEMA_OUT}/robogan_model_generated.h)
add_library(robogan_model_format INTERFACE)
add_dependencies(robogan_model_format robogan_model_schema)
target_include_directories(robogan_model_format INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The generated code, Builder and Verifier are header-only: no FlatBuffers library is linked,
# so cross builds need only the (architecture-independent) headers.
target_include_directories(robogan_model_format SYSTEM INTERFACE
  $<TARGET_PROPERTY:flatbuffers::flatbuffers,INTERFACE_INCLUDE_DIRECTORIES>)

# Writes .rgm model files from plain weight structs: the trainer's exporter and the runtime's
# tests. C++20, allocates; never linked into the field runtime.
add_library(robogan_model_writer src/model_writer.cpp)
target_link_libraries(robogan_model_writer PUBLIC robogan_model_format)
robogan_warnings(robogan_model_writer)
