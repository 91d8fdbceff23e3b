# The field runtime: allocation-free model loading and constrained design sampling.
# robogan_runtime depends only on FlatBuffers (headers and the generated schema) and header-only
# parts of shared/; it is C++17 without exceptions or RTTI, for small ARM Linux computers.
# Installed as robogan::runtime (cmake/RoboganInstall.cmake): its public headers name no
# FlatBuffers type, so the schema and FlatBuffers stay private to the build; a program that
# links it gets shared/'s designs, limits and terrains (robogan::shared) for its own use.
add_library(robogan_runtime
  src/status.cpp
  src/model.cpp
  src/model_file.cpp
  src/sampler.cpp
)
target_sources(robogan_runtime PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/robogan/runtime/arena_plan.hpp
  include/robogan/runtime/model.hpp
  include/robogan/runtime/model_file.hpp
  include/robogan/runtime/sampler.hpp
  include/robogan/runtime/status.hpp)
target_link_libraries(robogan_runtime PRIVATE $<BUILD_INTERFACE:robogan_model_format> INTERFACE robogan_shared)
target_compile_features(robogan_runtime PUBLIC cxx_std_17)
set_target_properties(robogan_runtime PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON EXPORT_NAME runtime)
target_compile_options(robogan_runtime PRIVATE -fno-exceptions -fno-rtti)
robogan_warnings(robogan_runtime)

# robogan_can: the module protocol on CAN (can/robogan.dbc, can/PROTOCOL.md), same rules.
add_subdirectory(can)

# robogan: the field terminal (start-up may allocate and throw; the queries do neither).
# One file per command group, see cli/commands.hpp.
add_executable(robogan
  cli/main.cpp
  cli/model_store.cpp
  cli/design_cmd.cpp
  cli/model_cmd.cpp
  cli/inventory_cmd.cpp
)
target_link_libraries(robogan PRIVATE robogan_runtime robogan_model_format robogan_can robogan_shared_io robogan_cli_support nlohmann_json::nlohmann_json)
# The shipped model is found relative to the program (README, Field computer), never by a path
# of this tree: the build tree gets the installed layout's copy beside its robogan
# (build/*/share/robogan/default.rgm for build/*/runtime/robogan), verified by the program itself
# in native builds.
target_compile_definitions(robogan PRIVATE ROBOGAN_DATA_FROM_BIN="${ROBOGAN_DATA_FROM_BIN}"
                           ROBOGAN_SYSTEM_MODEL_DIR="${ROBOGAN_SYSTEM_MODEL_DIR}")
set(shipped_model "$<TARGET_FILE_DIR:robogan>/${ROBOGAN_DATA_FROM_BIN}/default.rgm")
add_custom_command(TARGET robogan POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory "$<TARGET_FILE_DIR:robogan>/${ROBOGAN_DATA_FROM_BIN}"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ROBOGAN_MODEL} "${shipped_model}"
  COMMAND "$<$<NOT:$<BOOL:${CMAKE_CROSSCOMPILING}>>:$<TARGET_FILE:robogan>;model;verify;${shipped_model}>"
  COMMENT "shipped model beside robogan" COMMAND_EXPAND_LISTS VERBATIM)
# A new model file alone relinks robogan, so that the step above copies (and verifies) it.
set_property(TARGET robogan APPEND PROPERTY LINK_DEPENDS ${ROBOGAN_MODEL})
robogan_warnings(robogan)

# libFuzzer target for the loader: clang++ -fsanitize=fuzzer,address,undefined beside the main
# compiler, so the ordinary build has it whenever clang is installed (ROBOGAN_FUZZ=OFF skips it).
option(ROBOGAN_FUZZ "build runtime/fuzz_model_loader with clang++ when it is installed" ON)
find_program(ROBOGAN_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
if(ROBOGAN_FUZZ AND NOT ROBOGAN_CLANGXX AND NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "clang++ not found: the loader's fuzzer needs it (tools/install-deps.sh installs clang and "
                      "libclang-rt-14-dev); configure with -DROBOGAN_FUZZ=OFF to build without the fuzzer")
endif()
if(ROBOGAN_FUZZ AND ROBOGAN_CLANGXX AND NOT CMAKE_CROSSCOMPILING)
  set(fuzz_sources fuzz/fuzz_model_loader.cpp src/status.cpp src/model.cpp src/sampler.cpp)
  list(TRANSFORM fuzz_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  file(GLOB fuzz_headers ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/include/robogan/runtime/*.hpp
       ${PROJECT_SOURCE_DIR}/shared/include/robogan/*.hpp)
  set(fuzz_includes "$<TARGET_PROPERTY:robogan_runtime,INCLUDE_DIRECTORIES>")
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_model_loader
    COMMAND ${ROBOGAN_CLANGXX} -std=c++17 -O1 -g -fno-exceptions -fno-rtti
            -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
            "-I$<JOIN:${fuzz_includes},;-I>" ${fuzz_sources} -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_model_loader
    DEPENDS ${fuzz_sources} ${fuzz_headers} robogan_model_schema
    COMMAND_EXPAND_LISTS
    COMMENT "clang++ fuzz_model_loader (libFuzzer)"
    VERBATIM)
  # The CAN decoder, tracker and candump -L parser.
  set(can_fuzz_sources fuzz/fuzz_can_decoder.cpp can/src/protocol.cpp can/src/tracker.cpp can/src/candump_log.cpp)
  list(TRANSFORM can_fuzz_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  file(GLOB can_fuzz_headers ${CMAKE_CURRENT_SOURCE_DIR}/can/include/robogan/can/*.hpp)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decoder
    COMMAND ${ROBOGAN_CLANGXX} -std=c++17 -O1 -g -fno-exceptions -fno-rtti
            -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
            -I${CMAKE_CURRENT_SOURCE_DIR}/can/include ${can_fuzz_sources} -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decoder
    DEPENDS ${can_fuzz_sources} ${can_fuzz_headers}
    COMMENT "clang++ fuzz_can_decoder (libFuzzer)"
    VERBATIM)
  add_custom_target(fuzzers ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/fuzz_model_loader ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decoder)
  set(ROBOGAN_FUZZER ${CMAKE_CURRENT_BINARY_DIR}/fuzz_model_loader PARENT_SCOPE)
  set(ROBOGAN_CAN_FUZZER ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decoder PARENT_SCOPE)
endif()
