include(GoogleTest)

# The trainer's tests (not in runtime-only cross builds).
if(NOT ROBOGAN_RUNTIME_ONLY)
  add_executable(unit_tests
    unit/design_test.cpp
    unit/terrain_test.cpp
    unit/controller_test.cpp
    unit/simulation_test.cpp
    unit/evaluator_test.cpp
    unit/landscape_test.cpp
    unit/model_format_test.cpp
    unit/nn_test.cpp
    unit/trainer_test.cpp
  )
  target_link_libraries(unit_tests PRIVATE robogan_gan robogan_sim robogan_shared_io robogan_model_format GTest::gtest_main)
  robogan_warnings(unit_tests)
  gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  # The exported model in the runtime against the trainer's reference forward pass.
  add_executable(export_tests unit/export_test.cpp)
  target_link_libraries(export_tests PRIVATE robogan_gan robogan_runtime GTest::gtest_main)
  robogan_warnings(export_tests)
  gtest_discover_tests(export_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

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

  # Training end to end: resume after kill -9 and SIGINT, damaged inputs.
  add_test(NAME train_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_test.sh $<TARGET_FILE:robogan-train> $<TARGET_FILE:robogan>)
  set_tests_properties(train_cli PROPERTIES TIMEOUT 600)
  # Under mpirun (issue 7): evaluations per second on 1, 2, 3 ranks (bench_mpi.cpp says how to run),
  # identical results on 2 and 3 ranks, a lost rank stops the job resumably.
  if(ROBOGAN_HAVE_MPI)
    add_executable(bench_mpi bench/bench_mpi.cpp)
    target_link_libraries(bench_mpi PRIVATE robogan_sim_mpi benchmark::benchmark)
    robogan_warnings(bench_mpi)
    add_test(NAME mpi_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.sh $<TARGET_FILE:robogan-train> ${MPIEXEC_EXECUTABLE})
    set_tests_properties(mpi_cli PROPERTIES TIMEOUT 300)
  endif()
  # Learning works with the quick preset (about two minutes).
  add_test(NAME learning_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/learning_test.sh $<TARGET_FILE:robogan-train>)
  set_tests_properties(learning_quick PROPERTIES TIMEOUT 900)
endif()

# The field runtime: loader, sampler, no-heap check, benchmark. Test models come from the model
# writer with random weights; a double-precision reference forward pass checks the numbers.
add_library(runtime_test_support STATIC support/model_fixtures.cpp)
target_include_directories(runtime_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(runtime_test_support PUBLIC robogan_model_writer robogan_shared)
robogan_warnings(runtime_test_support)

add_executable(runtime_tests unit/runtime_loader_test.cpp unit/runtime_sampler_test.cpp)
target_link_libraries(runtime_tests PRIVATE robogan_runtime runtime_test_support GTest::gtest_main)
robogan_warnings(runtime_tests)
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Replaces malloc and operator new to count them, which sanitizers do themselves.
if(NOT ROBOGAN_SANITIZE)
  add_executable(runtime_no_heap_test unit/runtime_no_heap_test.cpp)
  target_link_libraries(runtime_no_heap_test PRIVATE robogan_runtime runtime_test_support GTest::gtest_main)
  robogan_warnings(runtime_no_heap_test)
  gtest_discover_tests(runtime_no_heap_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

if(TARGET benchmark::benchmark)
  add_executable(bench_runtime bench/bench_runtime.cpp)
  target_link_libraries(bench_runtime PRIVATE robogan_runtime runtime_test_support benchmark::benchmark)
  robogan_warnings(bench_runtime)
endif()

add_executable(make_test_model support/make_test_model.cpp)
target_link_libraries(make_test_model PRIVATE runtime_test_support robogan_shared_io)
robogan_warnings(make_test_model)

# The field terminal, end to end. A cross build's script runs the target's programs through
# small wrappers that call the emulator (qemu-user).
if(CMAKE_CROSSCOMPILING)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  foreach(prog robogan make_test_model)
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/run-${prog}
         CONTENT "#!/bin/sh\nexec ${emulator} $<TARGET_FILE:${prog}> \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    set(run_${prog} ${CMAKE_CURRENT_BINARY_DIR}/run-${prog})
  endforeach()
else()
  set(run_robogan $<TARGET_FILE:robogan>)
  set(run_make_test_model $<TARGET_FILE:make_test_model>)
endif()
add_test(NAME runtime_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/runtime_cli_test.sh ${run_robogan} ${run_make_test_model})
set_tests_properties(runtime_cli PROPERTIES TIMEOUT 600)

# The loader's fuzzer, a bounded smoke run (when clang is installed, runtime/CMakeLists.txt).
if(ROBOGAN_FUZZER)
  add_test(NAME fuzz_model_loader_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_smoke.sh ${ROBOGAN_FUZZER} $<TARGET_FILE:make_test_model> 20)
  set_tests_properties(fuzz_model_loader_smoke PROPERTIES TIMEOUT 120)
endif()
