# dyadic::control (src/CMakeLists.txt includes this file).
add_library(dyadic_control
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/signals.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/weights.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/node.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/graph.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/graph_controller.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/signal_trace.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/model_signals.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/update_extrapolation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/steady_state_fusion.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/constraint_fits.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/dynamical_constraints.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/boundary_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/cartpole_coordination.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/cartpole_controller.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/cartpole_min_time.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/biped_parts.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/biped_state_detection.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/biped_velocity_demand.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/biped_feet_coordination.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/biped_contact_forces.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/biped_demanded_accelerations.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/biped_controller.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/simbicon.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/scenario_controllers.cpp
)
add_library(dyadic::control ALIAS dyadic_control)
target_include_directories(dyadic_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_control PUBLIC dyadic::mechanics dyadic::lsq dyadic::sim yaml-cpp PRIVATE dyadic_control_baseline dyadic::sim_native Eigen3::Eigen fmt::fmt)
