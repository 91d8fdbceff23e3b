# The offline trainer: physics and batch evaluation (sim/), and the robogan-train command (cli/).
add_library(robogan_sim
  sim/controller.cpp
  sim/modular_policy.cpp
  sim/learned_controller.cpp
  sim/simulation.cpp
  sim/evaluator.cpp
  sim/rank_correlation.cpp
  sim/j_identity.cpp
  sim/urdf.cpp
)
target_include_directories(robogan_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robogan_sim PUBLIC robogan_shared Eigen3::Eigen PRIVATE robogan_shared_io PkgConfig::ODE)
robogan_warnings(robogan_sim)

# Networks on Eigen (nn/) and the RoboGAN method on top of them (gan/): BGAN losses, the EA of the
# self-guided data creation, the training loop with its checkpoint.
add_library(robogan_gan
  nn/layers.cpp
  nn/adam.cpp
  nn/port_softmax.cpp
  nn/serialize.cpp
  nn/state_io.cpp
  gan/networks.cpp
  gan/bgan_loss.cpp
  gan/adversarial_updates.cpp
  gan/policy_gradient.cpp
  gan/evolution.cpp
  gan/train_config.cpp
  gan/terrain_batch.cpp
  gan/inventory.cpp
  gan/trainer.cpp
  gan/design_ranking.cpp
  gan/export.cpp
  gan/head_samples.cpp
  gan/performance_head.cpp
)
target_include_directories(robogan_gan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robogan_gan PUBLIC robogan_sim robogan_shared Eigen3::Eigen robogan_model_format robogan_model_writer PRIVATE nlohmann_json::nlohmann_json)
robogan_warnings(robogan_gan)

# The learned controller's training (control/: evolution strategies on J's objective).
add_library(robogan_control control/policy_es.cpp)
target_include_directories(robogan_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robogan_control PUBLIC robogan_sim robogan_shared)
robogan_warnings(robogan_control)

# The paper's comparison methods (baselines/: random sampling, GA searches, the learned baselines).
add_library(robogan_baselines
  baselines/random_search.cpp
  baselines/ga_search.cpp
  baselines/learned_baseline.cpp
  baselines/fit2form.cpp
  baselines/molgan.cpp
  baselines/q_learning.cpp
)
target_include_directories(robogan_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robogan_baselines PUBLIC robogan_gan)
robogan_warnings(robogan_baselines)

# The MPI batch evaluator (sim/mpi_evaluator.hpp), only when MPI is built (top-level ROBOGAN_MPI).
if(ROBOGAN_HAVE_MPI)
  add_library(robogan_sim_mpi sim/mpi_evaluator.cpp)
  target_link_libraries(robogan_sim_mpi PUBLIC robogan_sim MPI::MPI_CXX)
  target_compile_definitions(robogan_sim_mpi PUBLIC ROBOGAN_HAVE_MPI)
  robogan_warnings(robogan_sim_mpi)
endif()

# What robogan-train's commands and the experiment suite share (cli/): errors, files, batch
# evaluators, exhaustive tables, progress lines.
add_library(robogan_train_support cli/common.cpp cli/ground_truth.cpp cli/progress.cpp)
target_include_directories(robogan_train_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robogan_train_support PUBLIC robogan_gan robogan_sim robogan_shared_io robogan_cli_support)
if(ROBOGAN_HAVE_MPI)
  target_link_libraries(robogan_train_support PUBLIC robogan_sim_mpi)
endif()
target_compile_definitions(robogan_train_support PRIVATE ROBOGAN_DATA_FROM_BIN="${ROBOGAN_DATA_FROM_BIN}")
robogan_warnings(robogan_train_support)

# The experiment suite (experiments/): its runner and method table, the paper's metrics, the
# runtime-backed generator queries, the quality figure, the report and its pictures.
add_library(robogan_experiments
  experiments/solution_metrics.cpp
  experiments/generator_proposer.cpp
  experiments/quality.cpp
  experiments/report.cpp
  experiments/plots.cpp
  experiments/landscape.cpp
  experiments/suite_methods.cpp
  experiments/suite_runner.cpp
  experiments/person_rules.cpp
  experiments/emergency_quality.cpp
  experiments/render.cpp
)
target_include_directories(robogan_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robogan_experiments PUBLIC robogan_baselines robogan_runtime robogan_model_writer robogan_train_support
                      nlohmann_json::nlohmann_json PRIVATE PkgConfig::CAIRO)
robogan_warnings(robogan_experiments)

add_executable(robogan-train cli/main.cpp cli/training_commands.cpp cli/experiment_command.cpp cli/landscape_command.cpp cli/sweep_command.cpp cli/robot_commands.cpp
               cli/control_command.cpp cli/head_commands.cpp)
target_link_libraries(robogan-train PRIVATE robogan_control robogan_experiments robogan_train_support robogan_runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
robogan_warnings(robogan-train)
# The shipped learned controller (models/controller.rgc, README: Learned controller) beside
# robogan-train as the installed layout has it: --controller learned finds it there.
set(ROBOGAN_CONTROLLER ${PROJECT_SOURCE_DIR}/models/controller.rgc)
add_custom_command(TARGET robogan-train POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory "$<TARGET_FILE_DIR:robogan-train>/${ROBOGAN_DATA_FROM_BIN}"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ROBOGAN_CONTROLLER}
          "$<TARGET_FILE_DIR:robogan-train>/${ROBOGAN_DATA_FROM_BIN}/controller.rgc"
  COMMENT "shipped controller beside robogan-train" VERBATIM)
# A POST_BUILD step runs only when the program links: a new controller.rgc alone must relink it,
# or the build tree keeps simulating with the policy it was first built with.
set_property(TARGET robogan-train APPEND PROPERTY LINK_DEPENDS ${ROBOGAN_CONTROLLER})
