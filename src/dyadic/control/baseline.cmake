# dyadic::control_baseline — the Åström–Furuta energy swing-up with LQR catch for the cart-pole
# (docs/baseline.md). A sim::Controller; reads its parameters from a model::Model. Eigen appears in
# its header (the linearisation and LQR types), so it is a public dependency. astrom_furuta_run:
# one swing-up on the native plant, shared by its tests and tools/baseline_measurements.cpp.
add_library(dyadic_control_baseline ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/astrom_furuta.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/astrom_furuta_run.cpp)
add_library(dyadic::control_baseline ALIAS dyadic_control_baseline)
target_include_directories(dyadic_control_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_control_baseline PUBLIC dyadic::sim dyadic::sim_native dyadic::mechanics Eigen3::Eigen)
