# thinktwice-gym leaderboard: every suite and every rule number that scores are measured under.
#
# Schema: tt_envs/leaderboard/benchmarks.py (unknown keys are errors). This file lives in
# tt_envs/leaderboard/data/ next to the route and scenario files (so an installed package has it);
# the top-level benchmarks.yaml of a checkout is a link to it. Route / scenario paths are relative
# to this folder. Effective rules of a suite = code defaults (tt_envs/leaderboard/rules.py)
# <- top-level `rules` <- the suite's `rules`; every result records suite_digest() =
# hash(effective rules, route file bytes, scenario file bytes). The route/scenario files are generated deterministically by
# `thinktwice routes generate --suite all` (seed 2023).
version: 1
description: CARLA Leaderboard 1.0 rules (SPEC 3) and the Town05 Long / Longest6 suites (SPEC 5) on our towns.

# Every rule number and penalty factor has one typed default in tt_envs/leaderboard/rules.py (CARLA
# Leaderboard 1.0, SPEC 3: tick 10 Hz, penalties 0.50/0.60/0.65/0.70/0.80, blocked 180 s, ...); this
# file names only the values that differ from it (e.g. longest6's stop_sign). Any Rules field may be
# set here, for every suite, or under a suite's own `rules`.
rules: {}

suites:
  town05_long:
    description: 10 long routes in the held-out town05 (SPEC 5 lengths +-10 %), dense scenarios, 120 vehicles, default weather.
    towns: [town05]
    routes: routes_town05_long.xml
    scenarios: scenarios_town05_long.json
    traffic: {vehicles: 120, pedestrians: default}
    repetitions: 3
    seeds: [0, 1, 2]
    training: false

  longest6:
    description: 36 routes, 6 in each of town01-town06, 700-2800 m (mean ~1.5 km), one weather x daylight pair per route, dense traffic, stop penalty 1.0.
    towns: [town01, town02, town03, town04, town05, town06]
    routes: routes_longest6.xml
    scenarios: scenarios_longest6.json
    traffic: {vehicles: default, pedestrians: default, density: 1.5}
    repetitions: 3
    seeds: [0, 1, 2]
    rules:
      penalties: {stop_sign: 1.0}
    training: false

  train_town01:
    description: 50 training routes of 200-600 m in town01.
    towns: [town01]
    routes: routes_train_town01.xml
    scenarios: scenarios_train_town01.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true

  train_town02:
    description: 50 training routes of 200-600 m in town02.
    towns: [town02]
    routes: routes_train_town02.xml
    scenarios: scenarios_train_town02.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true

  train_town03:
    description: 50 training routes of 200-600 m in town03.
    towns: [town03]
    routes: routes_train_town03.xml
    scenarios: scenarios_train_town03.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true

  train_town04:
    description: 50 training routes of 200-600 m in town04.
    towns: [town04]
    routes: routes_train_town04.xml
    scenarios: scenarios_train_town04.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true

  train_town06:
    description: 50 training routes of 200-600 m in town06.
    towns: [town06]
    routes: routes_train_town06.xml
    scenarios: scenarios_train_town06.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true

  smoke:
    description: 3 short routes (150-300 m) in town01 with a few scenarios, light traffic; for CI.
    towns: [town01]
    routes: routes_smoke.xml
    scenarios: scenarios_smoke.json
    traffic: {vehicles: 20, pedestrians: 10}
    repetitions: 1
    seeds: [0]
    training: false

  gen_val:
    description: 100 routes of 400-1200 m, 5 in each of the generated towns gen:1000-1019 (outside the training range gen:0-999; every family), scenarios, default traffic; validation of students and the teacher in towns they never saw.
    towns: [gen:1000-1019]
    routes: routes_gen_val.xml
    scenarios: scenarios_gen_val.json
    traffic: {vehicles: default, pedestrians: default}
    repetitions: 1
    seeds: 0
    training: true
