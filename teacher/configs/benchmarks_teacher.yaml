# Model-selection suites of the teacher and the students (never town05). teacher_val: the last 2 routes of
# each training suite (train_town01/03/04/06/02 routes 48, 49, with their scenarios), held out from the
# training env's suite-route sampling (teacher.env.EnvConfig.suite_holdout) and from collection. Both
# files are written by `python -m teacher.val_suites`, town by town in TRAINING_TOWNS order: town02 joined
# last, so its routes come last and the earlier ones are unchanged. Rules = benchmarks.yaml's top-level rules.
version: 1
description: Teacher validation suites (training towns only).

# every rule keeps its typed default (tt_envs/leaderboard/rules.py: CARLA Leaderboard 1.0)
rules: {}

suites:
  teacher_val:
    description: 10 held-out training-town routes (200-600 m), 2 per town01/03/04/06/02, with their scenarios, default traffic.
    towns: [town01, town03, town04, town06, town02]
    routes: data/routes_teacher_val.xml
    scenarios: data/scenarios_teacher_val.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true

  teacher_val_long:
    description: 15 routes of 1-2 km (22.7 km), 3 per town01/03/04/06/02, with scenarios, default traffic; the town05_long lengths, for re-scoring a run's best checkpoints (teacher.val_suites).
    towns: [town01, town03, town04, town06, town02]
    routes: data/routes_teacher_val_long.xml
    scenarios: data/scenarios_teacher_val_long.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true
