# Bad scenario files and the error each must give (tests/sim/scenario_test.cpp, ScenarioErrors).
#
# Every case is `base` edited: `replace` the first occurrence of a text `with` another, `append`
# a text, or a whole `text` instead of the base. Loading it as "t.yaml" (model paths relative to
# examples/) must throw model::ModelError whose what() is exactly one line that starts with
# "t.yaml:LINE: FIELD: " and contains `message`. ${EXAMPLES} stands for the examples directory.
#
# Lines of the base: 1 model, 2 duration, 3 sampling_period, 4 initial (5 x, 6 phi),
# 7 measurement (8 dofs, 9 noise, 10 seed), 11 controller (12 type, 13 gains); appended text
# starts at line 14.
base: |
  model: cartpole/cartpole.yaml
  duration: 2
  sampling_period: 0.01
  initial:
    x: {position: 1, rate: 0.5}
    phi: -pi/2
  measurement:
    dofs: [x, phi]
    noise: {x: {q: 0.1, qdot: 0.2}, phi: {q: 0.01}}
    seed: 42
  controller:
    type: pd
    gains: [{actuator: u1, kp: 10, kd: 2, q_ref: 0.5}]

cases:
  # Yaml
  - {text: "",
     line: 1, field: "scenario", message: "the file is empty"}
  - {text: "model: [a\n",
     line: 2, field: "yaml", message: ""}
  - {append: "---\nmodel: x\n",
     line: 15, field: "scenario", message: "a scenario file holds one YAML document"}
  - {text: "- a\n- b\n",
     line: 1, field: "scenario", message: "expected a scenario (keys: name, version, model"}
  - {append: "duration: 3\n",
     line: 14, field: "duration", message: "duplicate key (first given at line 2)"}

  # UnknownAndMissingKeys
  - {replace: "duration: 2", with: "duraton: 2",
     line: 2, field: "duraton", message: "unknown key (did you mean 'duration'?)"}
  - {replace: "duration: 2\n", with: "",
     line: 1, field: "duration", message: "required key is missing"}
  - {replace: "sampling_period: 0.01\n", with: "",
     line: 1, field: "sampling_period", message: "required key is missing"}
  - {replace: "model: cartpole/cartpole.yaml\n", with: "",
     line: 1, field: "model", message: "required key is missing"}
  - {replace: "seed: 42", with: "sead: 42",
     line: 10, field: "measurement.sead", message: "unknown key (did you mean 'seed'?)"}
  - {replace: "kd: 2", with: "kdd: 2",
     line: 13, field: "controller.gains[0].kdd", message: "unknown key (did you mean 'kd'?)"}
  - {append: "plant: {metod: rk4}\n",
     line: 14, field: "plant.metod", message: "unknown key (did you mean 'method'?)"}
  - {replace: "duration: 2", with: "duration:",
     line: 2, field: "duration", message: "no value given"}

  # WrongTypes
  - {replace: "duration: 2", with: "duration: [2]",
     line: 2, field: "duration", message: "expected a number, got a list"}
  - {replace: "duration: 2", with: "duration: '2'",
     line: 2, field: "duration", message: "got the string '2' (remove the quotes)"}
  - {replace: "duration: 2", with: "duration: two",
     line: 2, field: "duration", message: "expected a number, got 'two'"}
  - {replace: "model: cartpole/cartpole.yaml", with: "model: {file: x}",
     line: 1, field: "model", message: "expected a string, got a map"}
  - {replace: "dofs: [x, phi]", with: "dofs: x",
     line: 8, field: "measurement.dofs", message: "expected a list, got a scalar"}
  - {replace: "seed: 42", with: "seed: -1",
     line: 10, field: "measurement.seed", message: "expected a whole number >= 0, got '-1'"}
  - {replace: "seed: 42", with: "contact_debounce: 0",
     line: 10, field: "measurement.contact_debounce", message: "must be between 1 and 100 samples, got 0"}
  - {replace: "seed: 42", with: "contact_debounce: {on: 1, off: 101}",
     line: 10, field: "measurement.contact_debounce.off", message: "must be between 1 and 100 samples, got 101"}
  - {replace: "seed: 42", with: "contact_debounce: {on: 1, offf: 2}",
     line: 10, field: "measurement.contact_debounce.offf", message: "unknown key (did you mean 'off'?)"}
  - {replace: "seed: 42", with: "seed: 1.5",
     line: 10, field: "measurement.seed", message: "expected a whole number >= 0, got '1.5'"}
  - {replace: "seed: 42", with: "seed: 99999999999999999999999",
     line: 10, field: "measurement.seed", message: "is too large"}
  - {replace: "  x: {position: 1, rate: 0.5}", with: "  x: [1, 0.5]",
     line: 5, field: "initial.x", message: "expected an initial dof state (or a number: the position)"}
  - {append: "plant: {mujoco: {contacts: yes}}\n",
     line: 14, field: "plant.mujoco.contacts", message: "expected true or false, got 'yes'"}

  # NonPositiveAndNonFiniteTimes
  - {replace: "sampling_period: 0.01", with: "sampling_period: 0",
     line: 3, field: "sampling_period", message: "must be > 0, got 0"}
  - {replace: "sampling_period: 0.01", with: "sampling_period: -0.01",
     line: 3, field: "sampling_period", message: "must be > 0, got -0.01"}
  - {replace: "duration: 2", with: "duration: 0",
     line: 2, field: "duration", message: "must be > 0, got 0"}
  - {replace: "duration: 2", with: "duration: -1",
     line: 2, field: "duration", message: "must be > 0, got -1"}
  - {replace: "duration: 2", with: "duration: .nan",
     line: 2, field: "duration", message: "'.nan' is not a finite number"}
  - {replace: "duration: 2", with: "duration: .inf",
     line: 2, field: "duration", message: "'.inf' is not a finite number"}
  - {replace: "sampling_period: 0.01", with: "sampling_period: nan",
     line: 3, field: "sampling_period", message: "'nan' is not a finite number"}
  - {replace: "sampling_period: 0.01", with: "sampling_period: 1e-300",
     line: 3, field: "sampling_period", message: "sampling periods; at most 100000000 are allowed"}
  - {replace: "sampling_period: 0.01", with: "sampling_period: 3",
     line: 3, field: "sampling_period", message: "the sampling period 3 s is longer than the duration 2 s"}
  - {replace: "phi: -pi/2", with: "phi: -pi/0",
     line: 6, field: "initial.phi", message: "'-pi/0' is not a finite number"}
  - {append: "plant: {rtol: 0}\n",
     line: 14, field: "plant.rtol", message: "must be > 0, got 0"}

  # UnknownNames
  - {replace: "  phi: -pi/2", with: "  phj: -pi/2",
     line: 6, field: "initial.phj", message: "unknown dof (did you mean 'phi'?); the initial state (model 'cartpole') has: phi, x"}
  - {replace: "dofs: [x, phi]", with: "dofs: [x, phj]",
     line: 8, field: "measurement.dofs[1]", message: "unknown dof 'phj' (did you mean 'phi'?); model 'cartpole' has: phi, x"}
  - {replace: "actuator: u1", with: "actuator: u2",
     line: 13, field: "controller.gains[0].actuator", message: "unknown actuator 'u2' (did you mean 'u1'?); model 'cartpole' has: u1"}
  - {append: "actuator_limits: {force: [-1, 1]}\n",
     line: 14, field: "actuator_limits.force", message: "unknown actuator; the actuator limits (model 'cartpole') has: u1"}
  - {replace: "noise: {x:", with: "noise: {xx:",
     line: 9, field: "measurement.noise.xx", message: "unknown dof (did you mean 'x'?)"}
  - {append: "plant: {mujoco: {drop_hinges: [trak]}}\n",
     line: 14, field: "plant.mujoco.drop_hinges[0]", message: "unknown hinge 'trak' (did you mean 'track'?)"}
  - {replace: "dofs: [x, phi]", with: "dofs: [x, 'p hi']",
     line: 8, field: "measurement.dofs[1]", message: "bad name 'p hi'"}

  # Models
  - {replace: "cartpole/cartpole.yaml", with: "cartpole/nope.yaml",
     line: 1, field: "model", message: "no such file '${EXAMPLES}/cartpole/nope.yaml' (paths are relative to the scenario"}
  - {append: "controller_model: missing.yaml\n",
     line: 14, field: "controller_model", message: "no such file"}

  # Measurement
  - {replace: "dofs: [x, phi]", with: "dofs: [x, x]",
     line: 8, field: "measurement.dofs[1]", message: "dof 'x' is listed twice (first at line 8)"}
  - {replace: "dofs: [x, phi]", with: "dofs: [x]",
     line: 9, field: "measurement.noise.phi", message: "dof 'phi' is not measured (add it to measurement.dofs)"}
  - {replace: "{q: 0.1, qdot: 0.2}", with: "{q: -0.1, qdot: 0.2}",
     line: 9, field: "measurement.noise.x.q", message: "must be >= 0, got -0.1"}
  - {replace: "{q: 0.01}", with: "{sigma: 0.01}",
     line: 9, field: "measurement.noise.phi.sigma", message: "unknown key; the noise of a dof (standard deviations) has: q, qdot"}

  # Controllers
  - {replace: "type: pd", with: "type: lqr",
     line: 12, field: "controller.type", message: "unknown controller type 'lqr'; the types are: zero, constant, pd"}
  - {replace: "type: pd", with: "type: constant",
     line: 13, field: "controller.gains", message: "unknown key; a constant controller has: type, delay, u"}
  - {replace: "  type: pd\n  gains: [{actuator: u1, kp: 10, kd: 2, q_ref: 0.5}]", with: "  type: constant\n  u: [1, 2]",
     line: 13, field: "controller.u", message: "expected 1 value (one per actuator: u1), got 2"}
  - {replace: "  type: pd\n  gains: [{actuator: u1, kp: 10, kd: 2, q_ref: 0.5}]", with: "  type: constant",
     line: 11, field: "controller.u", message: "required key is missing"}
  - {replace: "  type: pd\n  gains: [{actuator: u1, kp: 10, kd: 2, q_ref: 0.5}]", with: "  type: constant\n  u: 3",
     line: 13, field: "controller.u", message: "expected a list (one value per actuator) or a map actuator: value"}
  - {replace: "  gains: [{actuator: u1, kp: 10, kd: 2, q_ref: 0.5}]", with: "  gains: [{actuator: u1, kp: 10}, {actuator: u1, kp: 1}]",
     line: 13, field: "controller.gains[1].actuator", message: "actuator 'u1' has a gain already (line 13)"}
  - {replace: "kp: 10", with: "kp: -10",
     line: 13, field: "controller.gains[0].kp", message: "must be >= 0, got -10"}
  - {replace: "kp: 10, ", with: "",
     line: 13, field: "controller.gains[0].kp", message: "required key is missing"}
  - {replace: "dofs: [x, phi]\n  noise: {x: {q: 0.1, qdot: 0.2}, phi: {q: 0.01}}", with: "dofs: [phi]",
     line: 12, field: "controller.gains[0]", message: "the law needs dof 'x', which is not measured"}
  - {replace: "actuator: u1,", with: "actuator: u1, dof: phi,",
     line: 13, field: "controller.gains[0].dof", message: "actuator 'u1' does not drive dof 'phi'"}
  - {replace: "type: pd", with: "tipe: pd",
     line: 12, field: "controller.tipe", message: "unknown key (did you mean 'type'?)"}

  # PlantAndOutput
  - {append: "plant: {method: euler}\n",
     line: 14, field: "plant.method", message: "expected kutta_merson or rk4, got 'euler'"}
  - {append: "plant: {backend: gazebo}\n",
     line: 14, field: "plant.backend", message: "expected native or mujoco, got 'gazebo'"}
  - {append: "plant: {mujoco: {contact_timeconst: 0}}\n",
     line: 14, field: "plant.mujoco.contact_timeconst", message: "must be > 0"}
  - {append: "plant: {mujoco: {integrator: rk4}}\n",
     line: 14, field: "plant.mujoco.integrator", message: "expected Euler, RK4 or implicit, got 'rk4'"}
  - {append: "output: {csv_every: 0}\n",
     line: 14, field: "output.csv_every", message: "must be between 1 and 1000000000, got 0"}
  - {append: "actuator_limits: {u1: [3, 1]}\n",
     line: 14, field: "actuator_limits.u1", message: "lower limit 3 is above the upper limit 1"}
  - {append: "version: 2\n",
     line: 14, field: "version", message: "unsupported format version 2"}

  # Disturbances (the base has bodies cart and pole, duration 2)
  # Ground
  - {append: "stop_after_fall: 1\n",
     line: 14, field: "stop_after_fall", message: "needs a legged model (contact normal dofs)"}
  - {text: "model: biped/biped.yaml\nduration: 2\nsampling_period: 0.01\nstop_after_fall: -0.5\n",
     line: 4, field: "stop_after_fall", message: "must be >= 0, got -0.5"}
  - {append: "ground: [[0, 0], [1, 0.1]]\n",
     line: 14, field: "ground", message: "expected a ground (keys: profile)"}
  - {append: "ground: {}\n",
     line: 14, field: "ground.profile", message: "required key is missing"}
  - {append: "ground: {profile: {x: 0}}\n",
     line: 14, field: "ground.profile", message: "expected a list of points [x, h], got a map"}
  - {append: "ground: {profile: [[0, 0]]}\n",
     line: 14, field: "ground.profile", message: "expected at least 2 points [x, h], got 1"}
  - {append: "ground:\n  profile:\n    - [0, 0]\n    - [1]\n",
     line: 17, field: "ground.profile[1]", message: "expected a point [x, h] (2 numbers [m]), got 1 number"}
  - {append: "ground:\n  profile:\n    - [0, 0]\n    - [2, 0.1]\n    - [1, 0]\n",
     line: 18, field: "ground.profile[2][0]", message: "x = 1 is not greater than the previous point's x = 2 (x must increase strictly; a step is a short steep ramp)"}
  - {append: "ground:\n  profile:\n    - [0, 0]\n    - [0, 0.1]\n",
     line: 17, field: "ground.profile[1][0]", message: "x = 0 is not greater than the previous point's x = 0"}
  - {append: "ground:\n  profile:\n    - [0, 0]\n    - [1, .inf]\n",
     line: 17, field: "ground.profile[1][1]", message: "'.inf' is not a finite number"}
  - {append: "ground: {profile: [[0, 0], [1, 0.1]]}\n",
     line: 14, field: "ground", message: "model 'cartpole' has no contacts (contact-normal dofs) for the ground to carry"}

  - {append: "disturbances: {t: 1, body: pole, impulse: [1, 0]}\n",
     line: 14, field: "disturbances", message: "expected a list, got a map"}
  - {append: "disturbances:\n  - [1, pole]\n",
     line: 15, field: "disturbances[0]", message: "expected a disturbance (keys: t, body, impulse, force, duration)"}
  - {append: "disturbances:\n  - {t: 1, body: pole, impuls: [1, 0]}\n",
     line: 15, field: "disturbances[0].impuls", message: "unknown key (did you mean 'impulse'?)"}
  - {append: "disturbances:\n  - {t: 1, body: pol, impulse: [1, 0]}\n",
     line: 15, field: "disturbances[0].body", message: "unknown body 'pol' (did you mean 'pole'?); model 'cartpole' has: cart, pole"}
  - {append: "disturbances:\n  - {t: 1, body: ground, impulse: [1, 0]}\n",
     line: 15, field: "disturbances[0].body", message: "'ground' is the ground, which cannot be pushed; model 'cartpole' has: cart, pole"}
  - {append: "disturbances:\n  - {t: 1, impulse: [1, 0]}\n",
     line: 15, field: "disturbances[0].body", message: "required key is missing"}
  - {append: "disturbances:\n  - {body: pole, impulse: [1, 0]}\n",
     line: 15, field: "disturbances[0].t", message: "required key is missing"}
  - {append: "disturbances:\n  - {t: 1, body: pole, impulse: [1, 0]}\n  - {body: cart, force: [1, 0], duration: 1}\n",
     line: 16, field: "disturbances[1].t", message: "required key is missing"}
  - {append: "disturbances:\n  - {t: -0.5, body: pole, impulse: [1, 0]}\n",
     line: 15, field: "disturbances[0].t", message: "must be >= 0, got -0.5"}
  - {append: "disturbances:\n  - {t: 2, body: pole, impulse: [1, 0]}\n",
     line: 15, field: "disturbances[0].t", message: "t = 2 s is not before the end of the run (duration 2 s)"}
  - {append: "disturbances:\n  - {t: 7.5, body: pole, force: [1, 0], duration: 1}\n",
     line: 15, field: "disturbances[0].t", message: "t = 7.5 s is not before the end of the run (duration 2 s)"}
  - {append: "disturbances:\n  - {t: .nan, body: pole, impulse: [1, 0]}\n",
     line: 15, field: "disturbances[0].t", message: "'.nan' is not a finite number"}
  - {append: "disturbances:\n  - {t: 1, body: pole, impulse: [1, 0], force: [1, 0], duration: 0.1}\n",
     line: 15, field: "disturbances[0].force", message: "a disturbance is an impulse or a force, not both (impulse at line 15)"}
  - {append: "disturbances:\n  - {t: 1, body: pole}\n",
     line: 15, field: "disturbances[0]", message: "a disturbance needs an impulse [N s] or a force [N] (with a duration [s])"}
  - {append: "disturbances:\n  - {t: 1, body: pole, duration: 0.1}\n",
     line: 15, field: "disturbances[0]", message: "a disturbance needs an impulse [N s] or a force [N]"}
  - {append: "disturbances:\n  - {t: 1, body: pole, force: [1, 0]}\n",
     line: 15, field: "disturbances[0].duration", message: "required key is missing"}
  - {append: "disturbances:\n  - {t: 1, body: pole, force: [1, 0], duration: 0}\n",
     line: 15, field: "disturbances[0].duration", message: "must be > 0, got 0"}
  - {append: "disturbances:\n  - {t: 1, body: pole, force: [1, 0], duration: -0.1}\n",
     line: 15, field: "disturbances[0].duration", message: "must be > 0, got -0.1"}
  - {append: "disturbances:\n  - {t: 1, body: pole, force: [1, 0], duration: .inf}\n",
     line: 15, field: "disturbances[0].duration", message: "'.inf' is not a finite number"}
  - {append: "disturbances:\n  - {t: 1, body: pole, impulse: [1, 0], duration: 0.1}\n",
     line: 15, field: "disturbances[0].duration", message: "an impulse is instantaneous: it takes no duration (a force does)"}
  - {append: "disturbances:\n  - {t: 1, body: pole, impulse: [1, 0, 0]}\n",
     line: 15, field: "disturbances[0].impulse", message: "expected 2 components ([x, y]: the planar model 'cartpole'), got 3"}
  - {append: "disturbances:\n  - {t: 1, body: pole, force: [1], duration: 0.1}\n",
     line: 15, field: "disturbances[0].force", message: "expected 2 components ([x, y]: the planar model 'cartpole'), got 1"}
  - {append: "disturbances:\n  - {t: 1, body: pole, impulse: 3}\n",
     line: 15, field: "disturbances[0].impulse", message: "expected a list of 2 numbers, got a scalar"}
  - {append: "disturbances:\n  - {t: 1, body: pole, impulse: [1, .nan]}\n",
     line: 15, field: "disturbances[0].impulse[1]", message: "'.nan' is not a finite number"}
  - {append: "disturbances:\n  - {t: 1, body: pole, force: [1e400, 0], duration: 0.1}\n",
     line: 15, field: "disturbances[0].force[0]", message: "'1e400' is out of the range of double"}
  # Report (the `report:` block of dyadic report)
  - {append: "report: 3\n",
     line: 14, field: "report", message: "expected a report block (keys: title, group"}
  - {append: "report: {title: t, grop: tuning}\n",
     line: 14, field: "report.grop", message: "unknown key (did you mean 'group'?)"}
  - {append: "report: {group: tuning}\n",
     line: 14, field: "report.title", message: "required key is missing"}
  - {append: "report: {title: [a, b]}\n",
     line: 14, field: "report.title", message: "expected a string, got a list"}
  - {append: "report: {title: t, groups: noise}\n",
     line: 14, field: "report.groups", message: "expected a list, got a scalar"}
  - {append: "report: {title: t, thesis_outcome: maybe}\n",
     line: 14, field: "report.thesis_outcome", message: "expected success or failure, got 'maybe'"}
  - {append: "report: {title: t, thesis_numbers: {trys: 3}}\n",
     line: 14, field: "report.thesis_numbers.trys", message: "unknown quantity (did you mean 'tries'?)"}
  - {append: "report: {title: t, thesis_numbers: {tries: three}}\n",
     line: 14, field: "report.thesis_numbers.tries", message: "expected a number"}
  - {append: "report: {title: t, tolerance: {tries: 0.5}}\n",
     line: 14, field: "report.tolerance", message: "a tolerance needs thesis_numbers to apply to"}
  - {append: "report: {title: t, thesis_numbers: {tries: 3}, tolerance: {peak_force: 0.5}}\n",
     line: 14, field: "report.tolerance.peak_force", message: "unknown quantity; the tolerances (of thesis_numbers) has: tries"}
  - {append: "report:\n  title: t\n  thesis_numbers: {peak_force: 100}\n  tolerance: {peak_force: -0.5}\n",
     line: 17, field: "report.tolerance.peak_force", message: "must be >= 0, got -0.5"}
