# dyadic::lsq — weighted least squares by dyadic reduction (stands alone: no model, no ga).
add_library(dyadic_lsq
  dyadic/lsq/problem.cpp
  dyadic/lsq/dense_reduction.cpp
  dyadic/lsq/reduction_structure.cpp
  dyadic/lsq/step_sequence.cpp
  dyadic/lsq/column_order.cpp
  dyadic/lsq/tail.cpp
  dyadic/lsq/plan.cpp
  dyadic/lsq/sparse_solve.cpp
  dyadic/lsq/codegen.cpp
)
add_library(dyadic::lsq ALIAS dyadic_lsq)
target_include_directories(dyadic_lsq PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The interpreter's loops aligned to 32 bytes: without it the biped's dynamical node moved by 6 % with
# unrelated edits elsewhere in the binary (code placement, docs/benchmarks.md "Biped control cycle").
set_source_files_properties(dyadic/lsq/sparse_solve.cpp PROPERTIES COMPILE_OPTIONS "-falign-loops=32")
target_link_libraries(dyadic_lsq PRIVATE SuiteSparse::colamd SuiteSparse::ccolamd SuiteSparse::amd SuiteSparse::suitesparseconfig)

# dyadic::io — file formats at the edges (Matrix Market). Uses lsq types, nothing in lsq uses it.
add_library(dyadic_io dyadic/io/matrix_market.cpp)
add_library(dyadic::io ALIAS dyadic_io)
target_include_directories(dyadic_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_io PUBLIC dyadic::lsq)

# dyadic::ga — vectors, unitary spinors, rigid displacements (chapter 2). Header-only.
add_library(dyadic_ga INTERFACE)
add_library(dyadic::ga ALIAS dyadic_ga)
target_include_directories(dyadic_ga INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# dyadic::model — bodies, hinges, dofs, actuators; the YAML loader; the MJCF exporter. Uses ga.
add_library(dyadic_model
  dyadic/model/model.cpp
  dyadic/model/yaml_fields.cpp
  dyadic/model/load_model.cpp
  dyadic/model/ground.cpp
  dyadic/model/mjcf_export.cpp
)
add_library(dyadic::model ALIAS dyadic_model)
target_include_directories(dyadic_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_model PUBLIC dyadic::ga PRIVATE yaml-cpp fmt::fmt)

# dyadic::mechanics — link-chain recursions (5.4)-(5.10) and the constraint tasks. Uses model, lsq.
add_library(dyadic_mechanics
  dyadic/mechanics/kinematics.cpp
  dyadic/mechanics/hinge_rows.cpp
  dyadic/mechanics/body_dynamics_rows.cpp
  dyadic/mechanics/joint_force_rows.cpp
  dyadic/mechanics/task.cpp
  dyadic/mechanics/dynamics.cpp
  dyadic/mechanics/forward_kinematics.cpp
  dyadic/mechanics/bounds.cpp
  dyadic/mechanics/energy.cpp
  dyadic/mechanics/state_vector.cpp
  dyadic/mechanics/position_increment.cpp
)
add_library(dyadic::mechanics ALIAS dyadic_mechanics)
target_include_directories(dyadic_mechanics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_mechanics PUBLIC dyadic::model dyadic::lsq)

# dyadic::sim — ODE integrators of the plant simulator (Kutta-Merson, RK4, events). Stands alone.
add_library(dyadic_sim_integrator dyadic/sim/integrator.cpp)
add_library(dyadic::sim_integrator ALIAS dyadic_sim_integrator)
target_include_directories(dyadic_sim_integrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# dyadic::sim_native — the native plant (the model's own tasks + Kutta-Merson + rigid bounds).
add_library(dyadic_sim_native dyadic/sim/native_plant.cpp)
add_library(dyadic::sim_native ALIAS dyadic_sim_native)
target_link_libraries(dyadic_sim_native PUBLIC dyadic::mechanics dyadic::sim_integrator)

# dyadic::sim_mujoco — the MuJoCo backend of the plant simulator: the exported MJCF compiled in
# MuJoCo, the maps between MuJoCo's coordinates and ours, and MujocoPlant (docs/mujoco-plant.md).
# Uses mechanics (and so lsq) only inside: body coordinates from hinge coordinates at reset, the
# small least-squares fits of the dropped hinges' coordinates.
add_library(dyadic_sim_mujoco dyadic/sim/mujoco_model.cpp dyadic/sim/mujoco_plant.cpp)
add_library(dyadic::sim_mujoco ALIAS dyadic_sim_mujoco)
target_include_directories(dyadic_sim_mujoco PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_sim_mujoco PUBLIC dyadic::model dyadic_mujoco PRIVATE dyadic::mechanics dyadic::lsq fmt::fmt)

# dyadic::sim — the sampled-data loop: scenario files, sensors (measurement model, noise), the basic
# controllers, the loop and its CSV/JSON outputs, the scoring of runs from the plant's true state
# (swing_up_metrics: the cart-pole benchmark; walk_metrics: legged runs). The plant backends are linked when their targets
# exist (dyadic_sim_native, dyadic_sim_mujoco above, in any order: generator expressions); without
# one, `make_plant` reports that backend as missing (DYADIC_HAVE_NATIVE_PLANT, DYADIC_HAVE_MUJOCO_PLANT).
# A backend without a target of its own may instead add its sources to this target, with its define.
add_library(dyadic_sim dyadic/sim/scenario.cpp dyadic/sim/report_info.cpp dyadic/sim/sensors.cpp dyadic/sim/basic_controllers.cpp dyadic/sim/run.cpp
  dyadic/sim/swing_up_metrics.cpp dyadic/sim/walk_metrics.cpp)
add_library(dyadic::sim ALIAS dyadic_sim)
# nlohmann_json is public: summary_json and WalkRecorder::to_json take and give its ordered_json.
target_link_libraries(dyadic_sim PUBLIC dyadic::mechanics dyadic::sim_integrator nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)
foreach(backend native mujoco)
  string(TOUPPER ${backend} BACKEND)
  target_link_libraries(dyadic_sim PUBLIC $<TARGET_NAME_IF_EXISTS:dyadic_sim_${backend}>)
  target_compile_definitions(dyadic_sim PRIVATE $<$<TARGET_EXISTS:dyadic_sim_${backend}>:DYADIC_HAVE_${BACKEND}_PLANT>)
endforeach()

# dyadic::control — the hierarchical controller framework (nodes, levels, graph, weight
# functions) and the controllers built with it. Uses mechanics and lsq; implements the
# sim::Controller interface of the sampled-data loop (sim/controller.hpp) — sim never uses control.
include(${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/control.cmake OPTIONAL)
# The Åström–Furuta baseline for the cart-pole (energy swing-up + LQR catch).
include(${CMAKE_CURRENT_SOURCE_DIR}/dyadic/control/baseline.cmake OPTIONAL)

# dyadic::report — the benchmark reports of `dyadic report`, one file per report: the cart-pole's
# (cartpole_report: its runs, scores, sweeps; cartpole_robustness, cartpole_fusion: its
# out-of-sample table and case 8's fusion experiment), the biped's (biped_report) and the biped's
# comparison with SIMBICON (biped_compare); and what they share: the report lists
# (examples/<benchmark>/report.yaml), the case files (cases), the agreement rule of a run with the
# thesis' case (its statement, numbers and tolerances: the case files' `report:` blocks,
# sim::ReportInfo), the per-run JSON rows, the threshold search and the run of a scenario with its
# files (scenario_run, which `dyadic simulate` uses too). Uses sim (the scenario and its report
# block, RunSummary) and, privately, control (the controllers the case files name).
add_library(dyadic_report dyadic/report/run_list.cpp dyadic/report/agreement.cpp dyadic/report/rows.cpp
            dyadic/report/threshold.cpp dyadic/report/cases.cpp dyadic/report/scenario_run.cpp
            dyadic/report/cartpole_report.cpp dyadic/report/cartpole_robustness.cpp dyadic/report/cartpole_fusion.cpp
            dyadic/report/biped_report.cpp dyadic/report/biped_compare.cpp)
add_library(dyadic::report ALIAS dyadic_report)
target_include_directories(dyadic_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_report PUBLIC dyadic::sim dyadic::model nlohmann_json::nlohmann_json PRIVATE dyadic::control yaml-cpp fmt::fmt)
