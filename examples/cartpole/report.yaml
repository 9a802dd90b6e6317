# The runs of `dyadic report cartpole` (docs/cartpole.md), in the report's order: per run its name
# (its directory cases/<name>/ of the report), the case file it runs (`scenario`, without .yaml, in
# cases/ or --cases DIR; default the name), the plant (native or mujoco; default the case file's plant.backend, else native) and the
# controller's label in the report. A run's title, table (group), start, the thesis' statement,
# numbers and tolerances are its case file's `report:` block, or the run's own `report:` block
# where one case file is run twice (the baselines, the MuJoCo runs). Format:
# docs/scenario-format.md, "Report lists".
benchmark: cartpole
runs:
  # The thesis' cases (section 6.1.3, Table 6.3).
  - {name: nominal, controller: hierarchical}
  - {name: case1, controller: hierarchical}
  - {name: case2, controller: hierarchical}
  - {name: case3, controller: hierarchical}
  - {name: case4, controller: hierarchical}
  - {name: case5, controller: hierarchical}
  - {name: case6, controller: hierarchical}
  - {name: case7, controller: hierarchical}
  - {name: case8, controller: hierarchical}
  - {name: case9, controller: hierarchical}
  - {name: case10, controller: hierarchical}
  # The baseline: Åström–Furuta (two tunings, docs/baseline.md) and ours, from starts A and B.
  - {name: af_fragile_A, controller: af_fragile}
  - {name: af_fragile_B, controller: af_fragile}
  - {name: af_robust_A, controller: af_robust}
  - {name: af_robust_B, controller: af_robust}
  - name: hier_baseline_A
    scenario: nominal
    controller: hierarchical
    report: {title: "Hierarchical, start A", group: baseline, start: "A"}
  - name: hier_baseline_B
    scenario: case4
    controller: hierarchical
    report: {title: "Hierarchical, start B", group: baseline, start: "B"}
  # On the MuJoCo plant (skipped in a build without it).
  - name: mujoco_nominal
    scenario: nominal
    plant: mujoco
    controller: hierarchical
    report: {title: "Nominal on the MuJoCo plant", group: mujoco, start: "A", thesis: "tuned case"}
  - name: mujoco_case4
    scenario: case4
    plant: mujoco
    controller: hierarchical
    report: {title: "Case 4 on the MuJoCo plant", group: mujoco, start: "B", thesis: "stabilised"}
