#!/usr/bin/env python3
"""results/stepping/compare.csv -> a markdown table (stdout): steps, wall
times and the metrics' changes, old fixed step against the adaptive step
with the certified finish (scripts/stepping_compare.sh)."""
import csv
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "results/stepping/compare.csv"
rows = list(csv.DictReader(open(path)))


def f(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return float("nan")


def rel(r, k):
    a, b = f(r, k + "_old"), f(r, k + "_new")
    if a == 0:
        return "%+.1e" % (b - a)
    return "%+.1e" % ((b - a) / abs(a))


print("| scene | converged old/new | steps old -> new | wall s old -> new | h_l | h_u | a | "
      "theta_u (deg) | theta_micro (deg) | energy | residual new |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    dth = f(r, "theta_u_deg_new") - f(r, "theta_u_deg_old")
    dtm = f(r, "theta_micro_deg_new") - f(r, "theta_micro_deg_old")
    print("| %s | %s/%s | %s -> %s | %.1f -> %.1f | %s | %s | %s | %+.3f | %+.3f | %s | %.1e |" % (
        r["scene"], r["converged_old"], r["converged_new"], r["steps_old"], r["steps_new"],
        f(r, "wall_s_old"), f(r, "wall_s_new"), rel(r, "h_l"), rel(r, "h_u"),
        rel(r, "contact_radius"), dth, dtm, rel(r, "energy"), f(r, "equilibrium_residual_new")))
