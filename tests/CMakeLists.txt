include(GoogleTest)

# ctest labels: sim (simulation-heavy cases), cli (commands end to end), qemu (real SocketCAN in a
# VM), fuzz, and fast on everything that takes seconds (`ctest --preset fast` runs those while you
# work; `ctest --preset release` runs all). A GoogleTest executable's cases are fast, except those
# SLOW names (a --gtest_filter pattern).
function(robogan_gtests target timeout_s)
  cmake_parse_arguments(A "" "SLOW" "" ${ARGN})
  if(A_SLOW)
    gtest_discover_tests(${target} TEST_FILTER "-${A_SLOW}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${timeout_s} LABELS fast)
    gtest_discover_tests(${target} TEST_FILTER "${A_SLOW}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${timeout_s} LABELS sim)
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_s} LABELS fast)
  endif()
endfunction()
function(robogan_label label)
  set_tests_properties(${ARGN} PROPERTIES LABELS ${label})
endfunction()

# The trainer's tests (not in runtime-only cross builds).
if(NOT ROBOGAN_RUNTIME_ONLY)
  add_executable(unit_tests
    unit/atomic_file_test.cpp
    unit/design_test.cpp
    unit/terrain_test.cpp
    unit/controller_test.cpp
    unit/rank_correlation_test.cpp
    unit/simulation_test.cpp
    unit/evaluator_test.cpp
    unit/landscape_test.cpp
    unit/inventory_test.cpp
    unit/model_format_test.cpp
    unit/nn_test.cpp
    unit/trainer_test.cpp
  )
  target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(unit_tests PRIVATE robogan_gan robogan_sim robogan_shared_io robogan_model_format GTest::gtest_main)
  robogan_warnings(unit_tests)
  robogan_gtests(unit_tests 600 SLOW "Landscape.*:Simulation.NoNonFiniteResultsAcrossModuleMixes:Simulation.MirroredDesignOnMirroredTerrainTravelsTheSame:ProcessPool.ResultsDoNotDependOnWorkerCountOrOrder:Trainer.RewardTermRaisesTheGeneratedJAndResumesExactly")

  # The learned controller and its training (issue 17).
  add_executable(control_tests unit/learned_controller_test.cpp)
  target_link_libraries(control_tests PRIVATE robogan_control robogan_sim GTest::gtest_main)
  robogan_warnings(control_tests)
  robogan_gtests(control_tests 600)

  # The URDF of every design against the simulator's bodies and joints (urdfdom parses it, as
  # check_urdf does: Debian liburdfdom-dev); check_urdf itself runs in tests/cli/robot_cli_test.sh.
  find_package(urdfdom REQUIRED)
  add_executable(urdf_tests unit/urdf_test.cpp)
  target_link_libraries(urdf_tests PRIVATE robogan_sim urdfdom::urdfdom_model GTest::gtest_main)
  robogan_warnings(urdf_tests)
  robogan_gtests(urdf_tests 300)

  # The exported model in the runtime against the trainer's reference forward pass.
  add_executable(export_tests unit/export_test.cpp unit/performance_head_test.cpp)
  target_link_libraries(export_tests PRIVATE robogan_gan robogan_runtime GTest::gtest_main)
  robogan_warnings(export_tests)
  robogan_gtests(export_tests 300)

  # The paper's comparison methods and the experiment suite's pieces.
  add_executable(experiment_tests unit/baselines_test.cpp unit/experiments_test.cpp unit/person_rules_test.cpp
                 unit/emergency_quality_test.cpp)
  target_include_directories(experiment_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(experiment_tests PRIVATE robogan_experiments robogan_baselines runtime_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
  robogan_warnings(experiment_tests)
  robogan_gtests(experiment_tests 300 SLOW "*EachBaseline.*:QLearning.*")

  # The build tree's shipped controller is the one in models/ (a new policy file relinks
  # robogan-train, whose POST_BUILD step copies it; it did not, and local runs kept the old one).
  add_test(NAME shipped_controller_current COMMAND ${CMAKE_COMMAND} -E compare_files
           $<TARGET_FILE_DIR:robogan-train>/${ROBOGAN_DATA_FROM_BIN}/controller.rgc ${PROJECT_SOURCE_DIR}/models/controller.rgc)
  set_tests_properties(shipped_controller_current PROPERTIES TIMEOUT 10 LABELS fast)

  # The command line, end to end: exit codes, messages, determinism across worker counts.
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:robogan-train>)
  set_tests_properties(cli PROPERTIES TIMEOUT 600 LABELS cli)

  # control-train (kill -9 and resume to the same state) and control-plot, end to end.
  add_test(NAME head_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/head_test.sh $<TARGET_FILE:robogan-train> $<TARGET_FILE:robogan>)
  set_tests_properties(head_cli PROPERTIES TIMEOUT 300 LABELS cli)
  add_test(NAME control_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/control_test.sh $<TARGET_FILE:robogan-train>)
  set_tests_properties(control_cli PROPERTIES TIMEOUT 300 LABELS "cli;fast")

  # tools/j-repeatability.py against eval's own figures.
  add_test(NAME j_repeatability_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/j_repeatability_test.sh $<TARGET_FILE:robogan-train>)
  set_tests_properties(j_repeatability_cli PROPERTIES TIMEOUT 300 LABELS "cli;fast")
  add_test(NAME ranking_ceiling_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/ranking_ceiling_test.sh)
  set_tests_properties(ranking_ceiling_cli PROPERTIES TIMEOUT 120 LABELS "cli;fast")
  add_test(NAME compare_quality_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_quality_test.sh)
  set_tests_properties(compare_quality_cli PROPERTIES TIMEOUT 120 LABELS "cli;fast")
  add_test(NAME tools_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/tools_test.sh)
  set_tests_properties(tools_cli PROPERTIES TIMEOUT 120 LABELS "cli;fast")

  # urdf (check_urdf on a sample of designs) and render, end to end.
  add_test(NAME robot_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/robot_cli_test.sh $<TARGET_FILE:robogan-train>)
  set_tests_properties(robot_cli PROPERTIES TIMEOUT 300 LABELS "cli;fast")

  # The shipped step ranks designs as a 4x finer exact reference does (a small sample; the full
  # 200-design check is `robogan-train fidelity`, see README).
  add_test(NAME fidelity_smoke COMMAND robogan-train fidelity --designs 40 --terrain-seeds 2 --min-rho 0.85)
  set_tests_properties(fidelity_smoke PROPERTIES TIMEOUT 600 LABELS sim)

  add_executable(bench_sim bench/bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE robogan_sim benchmark::benchmark)
  robogan_warnings(bench_sim)

  # Training end to end: resume after kill -9 and SIGINT, damaged inputs.
  add_test(NAME train_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_test.sh $<TARGET_FILE:robogan-train> $<TARGET_FILE:robogan>)
  set_tests_properties(train_cli PROPERTIES TIMEOUT 600 LABELS cli)
  # Under mpirun: evaluations per second on 1, 2, 3 ranks (bench_mpi.cpp says how to run),
  # identical results on 2 and 3 ranks, a lost rank stops the job resumably.
  if(ROBOGAN_HAVE_MPI)
    add_executable(bench_mpi bench/bench_mpi.cpp)
    target_link_libraries(bench_mpi PRIVATE robogan_sim_mpi benchmark::benchmark)
    robogan_warnings(bench_mpi)
    add_test(NAME mpi_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.sh $<TARGET_FILE:robogan-train> ${MPIEXEC_EXECUTABLE})
    # LeakSanitizer off for this one under the asan preset: Open MPI's plugins leak at exit from
    # modules already unloaded, so no suppression can name them; every other test checks our leaks.
    set_tests_properties(mpi_cli PROPERTIES TIMEOUT 1200 LABELS cli COST 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  # The experiment suite's --quick smoke run: every method and figure, resume, bad input.
  add_test(NAME experiment_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/experiment_test.sh $<TARGET_FILE:robogan-train>)
  # The longest tests first (COST, seconds on 2 cores under ctest -j2): on a fresh clone ctest has no
  # timings of its own, and a long test started last runs alone at the end.
  set_tests_properties(experiment_quick PROPERTIES TIMEOUT 1500 LABELS cli COST 430)
  # Learning works with the quick preset (about two minutes).
  add_test(NAME learning_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/learning_test.sh $<TARGET_FILE:robogan-train>)
  set_tests_properties(learning_quick PROPERTIES TIMEOUT 900 LABELS cli COST 75)
endif()

# The field runtime: loader, sampler, no-heap check, benchmark. Test models come from the model
# writer with random weights; a double-precision reference forward pass checks the numbers.
add_library(runtime_test_support STATIC support/model_fixtures.cpp)
target_include_directories(runtime_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(runtime_test_support PUBLIC robogan_model_writer robogan_shared)
robogan_warnings(runtime_test_support)

add_executable(runtime_tests unit/runtime_loader_test.cpp unit/runtime_sampler_test.cpp unit/hedge_test.cpp)
target_link_libraries(runtime_tests PRIVATE robogan_runtime runtime_test_support GTest::gtest_main)
robogan_warnings(runtime_tests)
target_compile_definitions(runtime_tests PRIVATE ROBOGAN_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
robogan_gtests(runtime_tests 300)

# Replaces malloc and operator new to count them, which sanitizers do themselves.
if(NOT ROBOGAN_SANITIZE)
  add_executable(runtime_no_heap_test unit/runtime_no_heap_test.cpp)
  target_link_libraries(runtime_no_heap_test PRIVATE robogan_runtime runtime_test_support GTest::gtest_main)
  robogan_warnings(runtime_no_heap_test)
  robogan_gtests(runtime_no_heap_test 300)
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
# The same for the runtime's shipped model (ROBOGAN_MODEL) beside robogan.
add_test(NAME shipped_model_current COMMAND ${CMAKE_COMMAND} -E compare_files
         $<TARGET_FILE_DIR:robogan>/${ROBOGAN_DATA_FROM_BIN}/default.rgm ${ROBOGAN_MODEL})
set_tests_properties(shipped_model_current PROPERTIES TIMEOUT 10 LABELS fast)
add_test(NAME runtime_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/runtime_cli_test.sh ${run_robogan} ${run_make_test_model})
set_tests_properties(runtime_cli PROPERTIES TIMEOUT 600 LABELS "cli;fast")
# tools/hedge-figures.py against robogan design's own answers and a made-up table.
add_test(NAME hedge_figures_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hedge_figures_test.sh ${run_robogan} ${run_make_test_model})
set_tests_properties(hedge_figures_cli PROPERTIES TIMEOUT 300 LABELS "cli;fast")

# The loader's fuzzer, a bounded smoke run (when clang is installed, runtime/CMakeLists.txt).
if(ROBOGAN_FUZZER)
  add_test(NAME fuzz_model_loader_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_smoke.sh ${ROBOGAN_FUZZER} $<TARGET_FILE:make_test_model> 20)
  set_tests_properties(fuzz_model_loader_smoke PROPERTIES TIMEOUT 120 LABELS fuzz)
endif()

# ---- CAN inventory (runtime/can, robogan inventory, robogan-kit) ----
add_executable(can_unit_tests unit/can_protocol_test.cpp unit/can_tracker_test.cpp unit/candump_log_test.cpp unit/can_clock_test.cpp)
target_link_libraries(can_unit_tests PRIVATE robogan_can robogan_shared GTest::gtest_main)
robogan_warnings(can_unit_tests)
robogan_gtests(can_unit_tests 60)

# 120,000 mixed frames: exact state, no heap allocation (own executable: it replaces operator new).
add_executable(can_alloc_test alloc/can_alloc_test.cpp)
target_link_libraries(can_alloc_test PRIVATE robogan_can robogan_shared)
robogan_warnings(can_alloc_test)
add_test(NAME can_alloc_flood COMMAND can_alloc_test)
add_test(NAME can_no_heap_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/no_heap_symbols.sh $<TARGET_FILE:robogan_can>)
robogan_label(fast can_alloc_flood can_no_heap_symbols)

# robogan inventory --replay on committed candump -L fixtures, and usage errors (any machine).
add_test(NAME can_inventory_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/inventory_cli_test.sh
         ${run_robogan} ${CMAKE_CURRENT_SOURCE_DIR}/can/fixtures ${run_make_test_model})
set_tests_properties(can_inventory_cli PROPERTIES TIMEOUT 120 LABELS "cli;fast")

# libFuzzer smoke run of the CAN decoder, tracker and log parser (built in runtime/CMakeLists.txt
# with clang++); the committed candump -L fixtures are read-only seeds.
if(ROBOGAN_CAN_FUZZER)
  add_test(NAME can_decoder_fuzz_smoke COMMAND bash -c "c=$(mktemp -d) && trap 'rm -rf $c' EXIT && $0 -seed=1 -runs=300000 -max_len=400 $c $1"
           ${ROBOGAN_CAN_FUZZER} ${CMAKE_CURRENT_SOURCE_DIR}/can/fixtures)
  set_tests_properties(can_decoder_fuzz_smoke PROPERTIES TIMEOUT 300 LABELS fuzz)
elseif(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME can_decoder_fuzz_smoke COMMAND sh -c "echo 'can_decoder_fuzz_smoke: clang++ not found (or ROBOGAN_FUZZ=OFF): install Debian package clang (tools/install-deps.sh)'; exit 1")
  robogan_label(fuzz can_decoder_fuzz_smoke)
endif()

# Real SocketCAN: vcan directly where the kernel has it, else qemu with Debian's kernel (tests/can/real_socketcan.sh).
# A missing prerequisite (qemu, busybox, can-utils, python3-can, the kernel package) fails, naming
# what to install; nothing is skipped. The guest runs the host's binaries: not in cross builds.
if(TARGET robogan-kit AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME can_kit_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/kit_cli_test.sh $<TARGET_FILE:robogan-kit>)
  set_tests_properties(can_kit_cli PROPERTIES TIMEOUT 60 LABELS "cli;fast")
  set(ROBOGAN_QEMU_CACHE ${CMAKE_BINARY_DIR}/qemu-cache)
  add_test(NAME can_vcan_integration COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/real_socketcan.sh ${ROBOGAN_QEMU_CACHE}
           ${CMAKE_CURRENT_SOURCE_DIR}/can/vcan_scenarios.sh $<TARGET_FILE:robogan> $<TARGET_FILE:robogan-kit>
           $<TARGET_FILE:make_test_model>)
  add_test(NAME can_vcan_python_can COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can/real_socketcan.sh ${ROBOGAN_QEMU_CACHE}
           ${CMAKE_CURRENT_SOURCE_DIR}/can/python_can_test.sh $<TARGET_FILE:robogan> $<TARGET_FILE:robogan-kit>
           ${PROJECT_SOURCE_DIR}/runtime/can/robogan.dbc ${CMAKE_CURRENT_SOURCE_DIR}/can/fixtures)
  # qemu is software emulation: alone (RUN_SERIAL, never beside CPU-heavy tests under ctest -j) and
  # with room for a loaded machine (the guest itself is limited to 280 s by real_socketcan.sh).
  set_tests_properties(can_vcan_integration can_vcan_python_can PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS qemu)
endif()

if(TARGET benchmark::benchmark)
  add_executable(bench_can bench/bench_can.cpp)
  target_link_libraries(bench_can PRIVATE robogan_can benchmark::benchmark)
  robogan_warnings(bench_can)
endif()
