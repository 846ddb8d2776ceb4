#!/usr/bin/env python3
"""Revisits in `mop experiment active` runs: for every particle-filter condition of each
OUT/active.json given, the angle on the view sphere from each view to the nearest earlier view
of the same trial (median, share below 10 deg and 5 deg).

usage: scripts/active_revisits.py OUT [OUT ...]
"""
import json
import math
import sys


def direction(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return (math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t))


def angle_deg(a, b):
    dot = sum(x * y for x, y in zip(a, b))
    return math.degrees(math.acos(max(-1.0, min(1.0, dot))))


def main(paths):
    if not paths:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for out in paths:
        path = out.rstrip("/") + "/active.json"
        try:
            with open(path) as f:
                run = json.load(f)
            conditions = run["conditions"]
        except (OSError, ValueError, KeyError, TypeError) as e:
            print(f"{path}: cannot read an active.json ({e})", file=sys.stderr)
            return 1
        for c in conditions:
            if not c["name"].startswith("pf"):
                continue
            nearest = []
            for trial in c["viewpoints_deg"]:
                views = [direction(t, p) for t, p in trial]
                for i in range(1, len(views)):
                    nearest.append(min(angle_deg(views[i], views[k]) for k in range(i)))
            if not nearest:
                continue
            nearest.sort()
            n = len(nearest)
            median = nearest[n // 2] if n % 2 else 0.5 * (nearest[n // 2 - 1] + nearest[n // 2])
            below10 = sum(d < 10 for d in nearest) / n
            below5 = sum(d < 5 for d in nearest) / n
            print(f"{out} {c['name']}: nearest earlier view median {median:.1f} deg, "
                  f"< 10 deg {below10:.2f}, < 5 deg {below5:.2f} ({n} views)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
