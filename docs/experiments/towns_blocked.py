"""What holds a blocked record? Drive gen_val records with the autopilot; once the ego has stood 25 s,
print what holds the ego (the autopilot's debug) and what holds that vehicle (the fleet's gaps, grant,
lanes, and whether its connector conflicts with the ego's). A route that ends without such a stand
prints its status and the seconds the ego stood in all. docs/experiments/towns.md, sessions 10-11.

    python docs/experiments/towns_blocked.py 73 78 90 [--stand 25]
"""
import argparse

import numpy as np
from tt_agents.registry import agent_factory
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_leaderboard.route import drive_record, suite_jobs, world_for

class Done(Exception):
    pass

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("routes", nargs="+", help="gen_val route ids")
parser.add_argument("--stand", type=float, default=25.0, help="seconds of standing before the diagnosis prints")
opts = parser.parse_args()
STAND_S = opts.stand
suite = load_benchmarks().suite("gen_val")
jobs = {j.route_id: j for j in suite_jobs(suite)}
for rid in opts.routes:
    job = jobs[rid]
    route = suite.route(rid)
    world = world_for(suite, route.town)
    made = agent_factory("autopilot")
    holder = {}
    def make():
        holder["a"] = made()
        return holder["a"]
    state = {"stood": 0.0, "printed": False, "total": 0.0}
    def look(w):
        a = holder.get("a")
        if w.ego.speed < 0.1:
            state["stood"] += w.dt
            state["total"] += w.dt
        else:
            state["stood"] = 0.0
        if state["stood"] >= STAND_S and not state["printed"]:
            state["printed"] = True
            d = a.debug
            f = w.fleet
            print(f"route {rid} ({route.town}) t={w.time:.1f}: ego stood {state['stood']:.0f} s at ({w.ego.x:.1f}, {w.ego.y:.1f}), "
                  f"yaw {np.degrees(w.ego.yaw):.0f} deg; autopilot reason {d.get('reason')} actor {d.get('actor')} dist {d.get('distance')}")
            i = d.get("actor")
            if isinstance(i, (int, np.integer)) and 0 <= i < f.n:
                gp, gg, gs = (g[i] for g in f.last_gaps)
                cm = w.cmap
                ln = int(f.path[i, 0])
                bx = f.boxes()[i]; print(f"  vehicle box {np.round(bx, 2).tolist()} (x, y, yaw, length, width?)")
                print(f"  vehicle {i}: v {f.v[i]:.2f} lane {ln} connector {bool(cm.lane_is_connector[ln])} s {f.s[i]:.1f} "
                      f"grant {f.grant[i]} stopped_for {f.stopped_for[i]:.0f} s starve {f.starve_s[i]:.0f}; gaps path {gp:.2f} geo {gg:.2f} stop {gs:.2f}")
                print(f"  vehicle path lanes {f.path[i].tolist()} connectors {[bool(cm.lane_is_connector[int(l)]) for l in f.path[i]]}")
            cm = w.cmap
            pr = cm.project(np.array([[w.ego.x, w.ego.y]]), np.array([w.ego.yaw]))
            el = int(pr.lane[0])
            print(f"  ego lane {el} connector {bool(cm.lane_is_connector[el])} s {pr.s[0]:.1f} of {cm.lane_length[el]:.1f} "
                  f"junction {int(cm.lane_junction[el])}; ego in junction disc {int(cm.in_junction(np.array([[w.ego.x, w.ego.y]]))[0])}")
            if isinstance(i, (int, np.integer)) and 0 <= i < f.n:
                vl = int(f.path[i, 0])
                print(f"  vehicle lane {vl} junction {int(cm.lane_junction[vl])} length {cm.lane_length[vl]:.1f}; "
                      f"vehicle in junction disc {int(cm.in_junction(f.boxes()[i:i+1, :2])[0])}")
                # the ego's next route lanes: does any conflict with the vehicle's connector?
                conf = f.conf
                rl = [int(x) for j, x in enumerate(w.route.lane) if j == 0 or x != w.route.lane[j - 1]]
                k = rl.index(el) if el in rl else -1
                nxt = rl[k:k + 3] if k >= 0 else []
                print(f"  ego route lanes from here {nxt} connectors {[bool(cm.lane_is_connector[x]) for x in nxt]}; "
                      f"conflict with vehicle's connector {[bool(conf.conflict[x, vl]) for x in nxt]}")
                # distance from the vehicle connector's centre line to the ego's centre
                poly = cm.lane_polyline(vl)
                dmin = np.min(np.hypot(poly[:, 0] - w.ego.x, poly[:, 1] - w.ego.y))
                print(f"  vehicle connector centre line passes {dmin:.2f} m from the ego's centre")
            raise Done
    try:
        rec = drive_record(world, make, suite.rules_for(), rid, route.keypoints, job.index, job.seed,
                           [s.as_json() for s in suite.scenario_defs.get(rid, [])], look, suite.weather_for(route, job.repetition))
        print(f"route {rid}: {rec['status']} (no {STAND_S:g} s stand; stood {state['total']:.0f} s in all, "
              f"route time {rec['meta']['duration_game']:.0f} s)")
    except Done:
        pass
