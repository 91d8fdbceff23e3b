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
target_link_libraries(robogan PRIVATE robogan_runtime robogan_can robogan_shared_io robogan_cli_support nlohmann_json::nlohmann_json)
target_compile_definitions(robogan PRIVATE ROBOGAN_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/default.rgm")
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
