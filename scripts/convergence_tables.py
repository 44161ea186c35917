#!/usr/bin/env python3
"""Tables of make convergence (scripts/convergence.sh): errors against the
exact Neumann lens, observed orders in h_cl, Richardson extrapolation of
the clamped scene.  Usage: convergence_tables.py results/convergence"""
import csv, math, sys

out = sys.argv[1]
rows = list(csv.DictReader(open(out + "/runs.csv")))
V0 = 2 * math.pi / 3


def cap_volume(a, th):
    c, s = math.cos(th), math.sin(th)
    return math.pi * a ** 3 * (2 - 3 * c + c ** 3) / (3 * s ** 3)


def lens(T, theta_eq=90.0):
    """Exact Neumann lens of volume 2 pi/3: sheet tension T outside, T -
    cos(theta_eq) under the drop (gamma_sv - gamma_sl = cos theta_eq)."""
    Tin = T - math.cos(math.radians(theta_eq))
    cu = (T * T - Tin * Tin + 1) / (2 * T)
    tu = math.acos(cu)
    tl = math.asin(math.sin(tu) / Tin)
    v1 = cap_volume(1.0, tu) + cap_volume(1.0, tl)
    a = (V0 / v1) ** (1 / 3)
    h = lambda t: a * (1 - math.cos(t)) / math.sin(t)
    return {"h_l": h(tl), "h_u": h(tu), "contact_radius": a,
            "theta_l": math.degrees(tl), "theta_u": math.degrees(tu)}


EXACT = {"lens2": lens(2.0), "lens4": lens(4.0)}
KEYS = ["h_l", "h_u", "contact_radius", "theta_l", "theta_u"]
ANG = {"theta_l", "theta_u"}


def err(key, v, ref):
    return v - ref if key in ANG else (v - ref) / ref


def order(e1, e2, e3):
    """Observed order from three levels at ratio 2: differences if no
    exact value (e = values), else errors."""
    d1, d2 = e1 - e2, e2 - e3
    if d1 == 0 or d2 == 0 or d1 / d2 <= 0:
        return float("nan")
    return math.log(abs(d1 / d2)) / math.log(2)


def val(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return float("nan")


with open(out + "/errors.csv", "w") as f:
    w = csv.writer(f)
    # the lens's h_l error in two parts: the contact line's depression
    # below the ridge (the exact outer sheet is flat at z = 0, so the
    # line's height is its error; h_l counts from the line) and the rest,
    # the base's bottom
    w.writerow(["case", "drop", "sheet", "h_cl", "converged"] +
               ["err_" + k for k in KEYS] + ["err_h_l_line", "err_h_l_bottom"] +
               ["theta_micro", "theta_micro_sheet", "steps", "wall_s"])
    for r in rows:
        ex = EXACT.get(r["case"])
        e = [("%.6g" % err(k, val(r, k), ex[k])) if ex else "" for k in KEYS]
        if ex:
            line = val(r, "contact_line_z") / ex["h_l"]
            e += ["%.6g" % line, "%.6g" % (err("h_l", val(r, "h_l"), ex["h_l"]) - line)]
        else:
            e += ["", ""]
        w.writerow([r["case"], r["drop"], r["sheet"], r["h_cl"], r["converged"]] + e +
                   [r["theta_micro"], r["theta_micro_sheet"], r["steps"], r["wall_s"]])

# four families of graded sheets: g1..g4 (the far spacing 0.2 under the
# base's centre), g1i..g4i (at most 0.1 under the whole base), r1..r4
# (g1i..g4i with the ring, --contact-transfer ring; lens cases only) and
# r1f..r4f (the ring, at most 0.05 under the base)
FAMILIES = {"g": "g%d", "gi": "g%di", "r": "r%d", "rf": "r%df"}
orders, rich = [], []
for case, fam in [(c, f) for c in sorted({r["case"] for r in rows}) for f in FAMILIES]:
    G = [FAMILIES[fam] % n for n in (1, 2, 3, 4)]
    for drop in sorted({r["drop"] for r in rows if r["case"] == case}):
        lv = {r["sheet"]: r for r in rows if r["case"] == case and r["drop"] == drop}
        if not all(s in lv for s in G[1:]):
            continue
        ex = EXACT.get(case)
        for k in KEYS + ["theta_micro_sheet"]:
            v3 = [val(lv[s], k) for s in G[1:]]
            p = order(*v3)
            row = [case, fam, drop, k] + ["%.7g" % x for x in v3] + ["%.3g" % p]
            if ex and k in ex:
                # against the exact value: order of the error itself
                e3 = [abs(x - ex[k]) for x in v3]
                pe = math.log(e3[1] / e3[2]) / math.log(2) if e3[2] > 0 and e3[1] > 0 else float("nan")
                pe1 = math.log(e3[0] / e3[1]) / math.log(2) if e3[1] > 0 and e3[0] > 0 else float("nan")
                row += ["%.3g" % pe1, "%.3g" % pe]
            else:
                row += ["", ""]
            orders.append(row)
            if case == "clamped" and k in KEYS:
                # Richardson on the three finest levels with the observed
                # order (bounded to [1, 4]; if undefined, order 1: safe side)
                pp = p if math.isfinite(p) else 1.0
                pp = min(max(pp, 1.0), 4.0)
                finf = v3[2] + (v3[2] - v3[1]) / (2 ** pp - 1)
                est = abs(v3[2] - v3[1]) / (2 ** pp - 1)
                def rel(x):
                    return (x - finf) if k in ANG else (x - finf) / finf
                rich.append([fam, drop, k, "%.7g" % finf, "%.3g" % pp, "%.3g" % (est if k in ANG else est / abs(finf))] +
                            ["%.4g" % rel(val(lv[s], k)) if s in lv else "" for s in ["coarse"] + G])

with open(out + "/orders.csv", "w") as f:
    w = csv.writer(f)
    w.writerow(["case", "family", "drop", "metric", "level2", "level3", "level4", "order_differences",
                "order_error_g2_g3", "order_error_g3_g4"])
    w.writerows(orders)
with open(out + "/richardson.csv", "w") as f:
    w = csv.writer(f)
    w.writerow(["family", "drop", "metric", "extrapolated", "order_used", "est_error_of_level4",
                "rel_coarse", "rel_level1", "rel_level2", "rel_level3", "rel_level4"])
    w.writerows(rich)
for name in ("errors", "orders", "richardson"):
    print(open(out + "/" + name + ".csv").read())
