# The runs of `dyadic report biped` (docs/biped-report.md), in the report's order: per run its name
# (its directory cases/<name>/ of the report), the case file it runs (`scenario`, without .yaml, in
# cases/ or --cases DIR; default the name) and the plant (native or mujoco; default the case file's plant.backend, else native). A run's
# title, the thesis' statement and figures are its case file's `report:` block, or the run's own
# `report:` block where a case file is run again (on the MuJoCo plant). Format:
# docs/scenario-format.md, "Report lists".
benchmark: biped
runs:
  - {name: stand}
  - {name: walk_0.1}
  - {name: walk_0.5}
  - {name: walk_1.0}
  - {name: walk_1.2}
  - {name: schedule}
  - {name: walk_back_0.4}        # beyond the thesis: walking backwards
  - {name: turn_back}            # beyond the thesis: forwards, then a smooth turn to backwards
  - {name: passive}              # no controller: the reference of the fall detection
  - name: mujoco_walk_0.5        # skipped in a build without the MuJoCo plant
    scenario: walk_0.5_mujoco    # walk_0.5 with debounced contact switches
    plant: mujoco
    report:
      title: "Walking, demanded 0.5 m/s, on the MuJoCo plant (debounced switches)"
      thesis: "tuned case, steady state after the second step"
      figures: "6.28-6.30"
  - {name: walk_back_0.4_mujoco} # on MuJoCo (the case file's plant.backend); skipped in a build without it
  - name: simbicon               # the baseline (docs/biped.md, "The SIMBICON baseline"): not the thesis'
    report:
      title: "SIMBICON baseline at 1 kHz (measures the full state)"
  - name: simbicon_100hz
    report:
      title: "SIMBICON baseline at 100 Hz, the thesis' sampling rate"
