#!/usr/bin/env python3
"""Whether a scenario with vessels leaves own ship a way out, by brute force.

Independent of seafield (nothing of its code is used): own ship turns at once at her
largest rate (`max_turn_rate`, degrees per minute; none: at once) to one side by a whole
number of 5-degree steps up to 180, or holds on, then holds the course reached; every
vessel holds its course and speed. The distance to every vessel, less the safety distance
and its radius, and to every circle obstacle, less the safety distance and its radius, is
sampled every 5 s for the horizon. The best manoeuvre's least margin is printed (Nm):
negative means no manoeuvre of the family keeps every distance.

    python3 scripts/way-out.py SCENARIO.toml [HORIZON_S]

A scenario that `seafield generate --encounters` wrote, e.g. the one of a breach in
`seafield bench --encounters`. Units: Nm, knots, seconds, degrees true.
"""
import math
import sys
import tomllib


def main():
    scenario = tomllib.load(open(sys.argv[1], "rb"))
    horizon_s = float(sys.argv[2]) if len(sys.argv) > 2 else 7200.0
    ship = scenario["ship"]
    vessels = scenario.get("vessels", [])
    circles = [o for o in scenario.get("obstacles", []) if "radius" in o and "center" in o]
    safety = scenario.get("planner", {}).get("safety_distance", 1.0)
    speed_nm_s = ship["speed"] / 3600.0
    rate_deg_s = ship.get("max_turn_rate", 1e9) / 60.0
    dt = 5.0

    def margin(side, turn_deg):
        x, y = ship["position"]
        course, turned, t, least = ship["course"], 0.0, 0.0, math.inf
        while t <= horizon_s:
            for v in vessels:
                c = math.radians(v["course"])
                s = v["speed"] / 3600.0 * t
                vx = v["position"][0] + s * math.sin(c)
                vy = v["position"][1] + s * math.cos(c)
                d = math.hypot(vx - x, vy - y) - safety - v.get("radius", 0.0)
                least = min(least, d)
            for o in circles:
                d = math.hypot(o["center"][0] - x, o["center"][1] - y) - o["radius"] - safety
                least = min(least, d)
            if turned < turn_deg:
                step = min(rate_deg_s * dt, turn_deg - turned)
                course += side * step
                turned += step
            x += speed_nm_s * dt * math.sin(math.radians(course))
            y += speed_nm_s * dt * math.cos(math.radians(course))
            t += dt
        return least

    best = max(
        (margin(side, turn), side, turn)
        for side in (-1, 1)
        for turn in range(0, 181, 5)
    )
    least, side, turn = best
    where = "hold on" if turn == 0 else f"{turn} deg to {'starboard' if side > 0 else 'port'}"
    print(f"best least margin {least:.4f} Nm ({where}); a way out: {'yes' if least >= 0 else 'no'}")


if __name__ == "__main__":
    main()
