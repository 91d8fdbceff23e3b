include(GoogleTest)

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
add_test(NAME train_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_test.sh $<TARGET_FILE:robogan-train>)
set_tests_properties(train_cli PROPERTIES TIMEOUT 600)
# Learning works with the quick preset (about two minutes).
add_test(NAME learning_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/learning_test.sh $<TARGET_FILE:robogan-train>)
set_tests_properties(learning_quick PROPERTIES TIMEOUT 900)
