include(GoogleTest)

add_executable(unit_tests
  unit/design_test.cpp
  unit/terrain_test.cpp
  unit/controller_test.cpp
  unit/simulation_test.cpp
  unit/evaluator_test.cpp
  unit/landscape_test.cpp
  unit/model_format_test.cpp
)
target_link_libraries(unit_tests PRIVATE robogan_sim robogan_shared_io robogan_model_format GTest::gtest_main)
robogan_warnings(unit_tests)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The command line, end to end: exit codes, messages, determinism across worker counts.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:robogan-train>)
set_tests_properties(cli PROPERTIES TIMEOUT 600)

# The shipped step ranks designs as a 4x finer exact reference does (a small sample; the full
# 200-design check is `robogan-train fidelity`, see README).
add_test(NAME fidelity_smoke COMMAND robogan-train fidelity --designs 40 --terrain-seeds 2 --min-rho 0.85)
set_tests_properties(fidelity_smoke PROPERTIES TIMEOUT 600)

add_executable(bench_sim bench/bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE robogan_sim benchmark::benchmark)
robogan_warnings(bench_sim)

# ---- CAN inventory (runtime/can, robogan inventory, robogan-kit) ----
add_executable(can_unit_tests unit/can_protocol_test.cpp unit/can_tracker_test.cpp unit/candump_log_test.cpp)
target_link_libraries(can_unit_tests PRIVATE robogan_can robogan_shared GTest::gtest_main)
robogan_warnings(can_unit_tests)
gtest_discover_tests(can_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# 120,000 mixed frames: exact state, no heap allocation (own executable: it replaces operator new).
add_executable(can_alloc_test alloc/can_alloc_test.cpp)
target_link_libraries(can_alloc_test PRIVATE robogan_can robogan_shared)
robogan_warnings(can_alloc_test)
add_test(NAME can_alloc_flood COMMAND can_alloc_test)
add_test(NAME can_no_heap_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/no_heap_symbols.sh $<TARGET_FILE:robogan_can>)

# robogan inventory --replay on committed candump -L fixtures, and usage errors (any machine).
add_test(NAME can_inventory_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/inventory_cli_test.sh
         $<TARGET_FILE:robogan> ${CMAKE_CURRENT_SOURCE_DIR}/can/fixtures)
set_tests_properties(can_inventory_cli PROPERTIES TIMEOUT 120)

# libFuzzer smoke run of the decoder, tracker and log parser (clang with -fsanitize=fuzzer).
find_program(ROBOGAN_CLANGXX NAMES clang++ clang++-14)
set(ROBOGAN_FUZZ_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/can_decoder_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/runtime/can/src/protocol.cpp ${PROJECT_SOURCE_DIR}/runtime/can/src/tracker.cpp
    ${PROJECT_SOURCE_DIR}/runtime/can/src/candump_log.cpp)
file(GLOB ROBOGAN_CAN_HEADERS ${PROJECT_SOURCE_DIR}/runtime/can/include/robogan/can/*.hpp)
if(ROBOGAN_CLANGXX)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decoder
    COMMAND ${ROBOGAN_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
            -fno-exceptions -fno-rtti -I${PROJECT_SOURCE_DIR}/runtime/can/include ${ROBOGAN_FUZZ_SOURCES}
            -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decoder
    DEPENDS ${ROBOGAN_FUZZ_SOURCES} ${ROBOGAN_CAN_HEADERS}
    COMMENT "clang++ -fsanitize=fuzzer fuzz_can_decoder" VERBATIM)
  add_custom_target(fuzz_can_decoder_build ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decoder)
  # New inputs go to the first corpus folder (in the build tree); the fixtures are read-only seeds.
  add_test(NAME can_decoder_fuzz_smoke COMMAND sh -c "mkdir -p fuzz_corpus && exec ./fuzz_can_decoder -seed=1 -runs=300000 -max_len=400 fuzz_corpus $0"
           ${CMAKE_CURRENT_SOURCE_DIR}/can/fixtures)
else()
  add_test(NAME can_decoder_fuzz_smoke COMMAND sh -c "echo 'clang++ not found: install Debian packages clang and libclang-rt-14-dev (tools/install-deps.sh)'; exit 1")
endif()
set_tests_properties(can_decoder_fuzz_smoke PROPERTIES TIMEOUT 300)

# Real SocketCAN: vcan directly where the kernel has it, else qemu with Debian's kernel (FACTS §6).
# Skipped (exit 77) only when the kernel package cannot be fetched.
if(TARGET robogan-kit)
  set(ROBOGAN_QEMU_CACHE ${CMAKE_BINARY_DIR}/qemu-cache)
  add_test(NAME can_vcan_integration COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/real_socketcan.sh ${ROBOGAN_QEMU_CACHE}
           ${CMAKE_CURRENT_SOURCE_DIR}/can/vcan_scenarios.sh $<TARGET_FILE:robogan> $<TARGET_FILE:robogan-kit>)
  add_test(NAME can_vcan_python_can COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/real_socketcan.sh ${ROBOGAN_QEMU_CACHE}
           ${CMAKE_CURRENT_SOURCE_DIR}/can/python_can_test.sh $<TARGET_FILE:robogan> $<TARGET_FILE:robogan-kit>
           ${PROJECT_SOURCE_DIR}/runtime/can/robogan.dbc ${CMAKE_CURRENT_SOURCE_DIR}/can/fixtures)
  set_tests_properties(can_vcan_integration can_vcan_python_can PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77)
endif()

add_executable(bench_can bench/bench_can.cpp)
target_link_libraries(bench_can PRIVATE robogan_can benchmark::benchmark)
robogan_warnings(bench_can)
