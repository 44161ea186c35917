#!/usr/bin/python3
"""The paper's nine figures from the study runs (make fig1 ... fig9, make figures).

    scripts/figures.py figN [--set coarse|paper]

Each study is the runs file results/<study>/runs.txt (coarse) or runs_paper.txt
(the paper's meshes); the run directories are the --out of its lines, run by
scripts/sweep.sh.  A point is an equilibrium when the run exited 0 with
"converged": true and the stretching had finished (t_final >= t_relax +
strain / strain_rate); every other point is drawn hollow.  Images go to
results/figures/figN_<name>.png and .pdf (the paper set: results/figures/paper/),
the numbers behind them to results/<study>/figtable_<set>.csv.
"""
import argparse
import csv
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

HOLLOW_NOTE = "hollow: not at equilibrium"
COLORS = {"clamped": "tab:green", "controlled": "tab:orange", "free": "tab:blue"}
THETA_COLORS = {60: "tab:blue", 90: "tab:orange", 120: "tab:green"}


# ---------------------------------------------------------------- runs

def parse_line(line):
    tok = line.split()
    args = {}
    i = 0
    while i < len(tok):
        t = tok[i]
        if t.startswith("--") and "=" in t:
            k, v = t[2:].split("=", 1)
            args[k] = v
        elif t.startswith("--") and i + 1 < len(tok) and not tok[i + 1].startswith("--"):
            args[t[2:]] = tok[i + 1]
            i += 1
        else:
            args[t[2:]] = True
        i += 1
    return args


class Run:
    def __init__(self, line):
        self.line = line
        self.args = parse_line(line)
        self.out = self.args["out"]
        self.summary = None
        sj = os.path.join(self.out, "summary.json")
        if os.path.exists(sj):
            with open(sj) as f:
                self.summary = json.load(f)
        rcf = os.path.join(self.out, "run.rc")
        self.rc = int(open(rcf).read().strip()) if os.path.exists(rcf) else (0 if self.summary else None)

    def arg(self, k, default=None, conv=float):
        v = self.args.get(k, default)
        return conv(v) if v is not None else None

    def __getitem__(self, k):
        return self.summary[k] if self.summary and k in self.summary else float("nan")

    @property
    def ok(self):
        """A state to draw: the run finished (exit 0).  Failed runs (exit 3,
        last good state kept) are not drawn but named in the legend."""
        return self.summary is not None and self.rc == 0

    @property
    def failed(self):
        return self.summary is not None and self.rc not in (0, None)

    @property
    def equilibrium(self):
        s = self.summary
        if not s or self.rc != 0 or not s.get("converged"):
            return False
        inp = s.get("inputs", {})
        strain = inp.get("strain", 0.0) or 0.0
        t_end_stretch = inp.get("t_relax", 0.05) + (strain / inp.get("strain_rate", 1.0) if strain > 0 else 0)
        return s.get("t_final", 0) >= t_end_stretch - 1e-9


def load_runs(study, rset):
    f = os.path.join("results", study, "runs.txt" if rset == "coarse" else "runs_paper.txt")
    runs = []
    with open(f) as fh:
        for line in fh:
            line = line.strip()
            if line and not line.startswith("#"):
                runs.append(Run(line))
    return runs


def write_table(study, rset, runs, keys):
    path = os.path.join("results", study, "figtable_%s.csv" % rset)
    cols = ["out", "exit", "converged", "equilibrium", "t_final", "steps", "wall_s"] + keys
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in runs:
            if not r.ok:
                w.writerow([r.out, r.rc, "", "", ""] + [""] * (len(cols) - 5))
                continue
            w.writerow([r.out, r.rc, r["converged"], r.equilibrium, r["t_final"], r["steps"], r["wall_s"]] +
                       [r[k] for k in keys])
    os.replace(path + ".tmp", path)


def point(ax, x, y, run, color, marker="o", **kw):
    ax.plot([x], [y], marker=marker, color=color, ls="none",
            mfc=color if run.equilibrium else "none", **kw)


def series(ax, xs, ys, runs, color, marker="o", label=None, ls="-"):
    """A line through all points, markers filled at equilibrium, hollow otherwise."""
    order = np.argsort(xs)
    xs, ys = np.asarray(xs)[order], np.asarray(ys)[order]
    runs = [runs[i] for i in order]
    ax.plot(xs, ys, ls=ls, color=color, label=label, lw=1.2)
    for x, y, r in zip(xs, ys, runs):
        point(ax, x, y, r, color, marker, ms=6)


def hollow_legend(ax, runs, **kw):
    if any(r.ok and not r.equilibrium for r in runs):
        ax.plot([], [], "o", mfc="none", color="gray", label=HOLLOW_NOTE)
    for r in runs:
        if r.failed:
            ax.plot([], [], "x", color="red", label="failed (exit %d, not drawn): %s" % (r.rc, os.path.basename(r.out)))
    ax.legend(**kw)


def save(fig, name, rset):
    d = "results/figures" if rset == "coarse" else "results/figures/paper"
    os.makedirs(d, exist_ok=True)
    for ext in ("png", "pdf"):
        p = os.path.join(d, "%s.%s" % (name, ext))
        fig.savefig(p + ".tmp." + ext, dpi=150, bbox_inches=None if name.startswith("fig3") else "tight")
        os.replace(p + ".tmp." + ext, p)
    print("figures: %s/%s.png" % (d, name))
    plt.close(fig)


# ---------------------------------------------------------------- files

def read_msh(path):
    """gmsh 2.2 ASCII: nodes (n x 3) and triangles (m x 3, 0-based)."""
    with open(path) as f:
        lines = f.read().split("\n")
    i = lines.index("$Nodes")
    n = int(lines[i + 1])
    ids, xyz = {}, []
    for k in range(n):
        p = lines[i + 2 + k].split()
        ids[int(p[0])] = k
        xyz.append([float(v) for v in p[1:4]])
    i = lines.index("$Elements")
    m = int(lines[i + 1])
    tris, tags = [], []
    for k in range(m):
        p = [int(v) for v in lines[i + 2 + k].split()]
        if p[1] == 2:
            nt = p[2]
            tris.append([ids[v] for v in p[3 + nt:6 + nt]])
            tags.append(p[3] if nt > 0 else 0)
    return np.array(xyz), np.array(tris), np.array(tags)


def read_vtu(path):
    """Our ASCII VTU: points, triangles, point/cell data arrays by name."""
    with open(path) as f:
        txt = f.read()
    arrays = {}
    for m in re.finditer(r'<DataArray([^>]*)>(.*?)</DataArray>', txt, re.S):
        attrs, body = m.group(1), m.group(2)
        name = re.search(r'Name="([^"]*)"', attrs)
        ncomp = re.search(r'NumberOfComponents="(\d+)"', attrs)
        a = np.array(body.split(), dtype=float)
        nc = int(ncomp.group(1)) if ncomp else 1
        if nc > 1:
            a = a.reshape(-1, nc)
        arrays[name.group(1) if name else "points"] = a
    tri = arrays["connectivity"].astype(int).reshape(-1, 3)
    return arrays["points"], tri, arrays


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}


# ---------------------------------------------------------------- figures

def fig1(rset):
    mesh = "coarse" if rset == "coarse" else "fine"
    xd, td, _ = read_msh("meshes/drop_%s.msh" % mesh)
    xs, ts, _ = read_msh("meshes/sheet_%s.msh" % mesh)
    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot(111, projection="3d")
    ax.add_collection3d(Poly3DCollection(xs[ts], facecolor=(0.80, 0.62, 0.42, 0.35), edgecolor=(0.55, 0.35, 0.2, 0.6), lw=0.3))
    cap = td[np.mean(xd[td][:, :, 2], axis=1) > 1e-9]
    ax.add_collection3d(Poly3DCollection(xd[cap], facecolor=(0.35, 0.55, 0.9, 0.45), edgecolor=(0.1, 0.25, 0.7, 0.8), lw=0.4))
    ax.scatter(xs[:, 0], xs[:, 1], xs[:, 2], s=2, color="saddlebrown", label="sheet vertices (%d)" % len(xs))
    ax.scatter(xd[:, 0], xd[:, 1], xd[:, 2], s=3, color="navy", label="droplet vertices (%d)" % len(xd), depthshade=False)
    ax.set_xlim(-2, 2); ax.set_ylim(-2, 2); ax.set_zlim(-0.5, 1.5)
    ax.set_box_aspect((4, 4, 2))
    ax.set_xlabel("x / R0"); ax.set_ylabel("y / R0"); ax.set_zlabel("z / R0")
    ax.view_init(elev=28, azim=-60)
    ax.legend(loc="upper left")
    ax.set_title("Meshes (%s): droplet (blue, %d triangles) on the sheet (brown, %d triangles)"
                 % (mesh, len(td), len(ts)), fontsize=10)
    save(fig, "fig1_mesh", rset)


def fig2(rset):
    E, nu = 1531.39, 0.49
    d = np.logspace(-3, -1, 200)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(d, 1.5 * E * d / (1 + nu), label=r"$\kappa_S = 3Ed/2(1+\nu)$")
    ax.loglog(d, 1.5 * nu * E * d / (1 - nu ** 2), "--", label=r"$\kappa_A = 3\nu Ed/2(1-\nu^2)$")
    ax.loglog(d, E * d ** 3 / (12 * (1 - nu ** 2)), label=r"$\kappa_b = Ed^3/12(1-\nu^2)$")
    ax.axvspan(0.01, 0.045, color="gray", alpha=0.25, label="thicknesses used, 0.01-0.045")
    ax.set_xlabel(r"sheet thickness $d/R_0$")
    ax.set_ylabel(r"modulus ($\kappa_S,\kappa_A$ in $\gamma_{lg}$; $\kappa_b$ in $\gamma_{lg}R_0^2$)")
    ax.set_title(r"Sheet moduli, $E = 1$ MPa ($ER_0/\gamma_{lg}$ = 1531.39), $\nu$ = 0.49", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=9)
    save(fig, "fig2_moduli", rset)


def clamped_run(runs, d, th):
    for r in runs:
        if abs(r.arg("thickness") - d) < 1e-12 and abs(r.arg("theta-eq") - th) < 1e-12:
            return r
    return None


def draw_scene(ax, run, vmin, vmax, cmap="coolwarm"):
    """Cutaway through the droplet centre: the back half (y > 0) of sheet and
    droplet, seen from the front, so the lens profile shows."""
    xs, ts, arr = read_vtu(os.path.join(run.out, "sheet_final.vtu"))
    xd, td, _ = read_vtu(os.path.join(run.out, "drop_final.vtu"))
    dz = arr["vertical_displacement"]
    ts = ts[(xs[ts][:, :, 1].mean(axis=1) > 0) & (np.abs(xs[ts][:, :, 0]).max(axis=1) < 1.65) &
            (xs[ts][:, :, 1].max(axis=1) < 1.65)]
    td = td[xd[td][:, :, 1].mean(axis=1) > 0]
    norm = plt.Normalize(vmin, vmax)
    col = plt.get_cmap(cmap)(norm(dz[ts].mean(axis=1)))
    ax.add_collection3d(Poly3DCollection(xs[ts], facecolors=col, edgecolor=(0.3, 0.3, 0.3, 0.15), lw=0.2))
    ax.add_collection3d(Poly3DCollection(xd[td], facecolor=(0.55, 0.75, 1.0, 0.12), edgecolor=(0.1, 0.25, 0.75, 0.55), lw=0.3))
    ax.set_xlim(-1.6, 1.6); ax.set_ylim(0, 1.6); ax.set_zlim(-0.6, 1.0)
    ax.set_box_aspect((3.2, 1.6, 1.6))
    ax.view_init(elev=22, azim=-90)
    ax.set_axis_off()


def fig3(rset):
    runs = load_runs("clamped", rset)
    panels = [(0.01, 90), (0.02, 90), (0.045, 90), (0.01, 60), (0.01, 90), (0.01, 120)]
    have = [clamped_run(runs, d, th) for d, th in panels]
    vals = []
    for r in have:
        if r and r.ok and os.path.exists(os.path.join(r.out, "sheet_final.vtu")):
            vals.append(np.abs(read_vtu(os.path.join(r.out, "sheet_final.vtu"))[2]["vertical_displacement"]).max())
    vmax = max(vals) if vals else 1.0
    fig = plt.figure(figsize=(15, 6.5))
    for k, ((d, th), r) in enumerate(zip(panels, have)):
        ax = fig.add_subplot(2, 3, k + 1, projection="3d")
        if not (r and r.ok):
            ax.set_title("d = %g, %g deg: no run" % (d, th)); ax.set_axis_off(); continue
        draw_scene(ax, r, -vmax, vmax)
        ax.set_title(r"$d/R_0$ = %g, $\theta_{eq}$ = %g$^\circ$%s" % (d, th, "" if r.equilibrium else "\n(NOT at equilibrium)"),
                     fontsize=11)
    sm = plt.cm.ScalarMappable(cmap="coolwarm", norm=plt.Normalize(-vmax, vmax))
    cb = fig.colorbar(sm, cax=fig.add_axes([0.9, 0.2, 0.012, 0.55]))
    cb.set_label(r"sheet vertical displacement $\Delta z / R_0$")
    fig.subplots_adjust(wspace=0.0, hspace=0.0, left=0.0, right=0.88)
    fig.suptitle("Clamped sheet (%s meshes; matplotlib 3D render of sheet_final.vtu / drop_final.vtu, cut at y = 0)\n"
                 "top: %s = 90%s, d varies; bottom: d = 0.01, %s varies" % (
                     "coarse" if rset == "coarse" else "fine", r"$\theta_{eq}$", r"$^\circ$", r"$\theta_{eq}$"), fontsize=11)
    save(fig, "fig3_snapshots", rset)


def fig4(rset):
    runs = load_runs("clamped", rset)
    keys = ["h_l", "h_u", "h", "theta_l_deg", "theta_u_deg", "theta_macro_deg", "theta_micro_deg", "contact_radius"]
    write_table("clamped", rset, runs, keys)
    fig, axs = plt.subplots(2, 2, figsize=(11, 8))
    for th in (60, 90, 120):
        rs = [r for r in runs if r.ok and abs(r.arg("theta-eq") - th) < 1e-9]
        d = [r.arg("thickness") for r in rs]
        c = THETA_COLORS[th]
        series(axs[0, 0], d, [r["h_l"] for r in rs], rs, c, "v", r"$h_l$, %d$^\circ$" % th)
        series(axs[0, 0], d, [r["h_u"] for r in rs], rs, c, "^", r"$h_u$, %d$^\circ$" % th, ls="--")
        series(axs[0, 1], d, [r["h"] for r in rs], rs, c, "o", r"%d$^\circ$" % th)
        series(axs[1, 0], d, [r["theta_l_deg"] for r in rs], rs, c, "v", r"$\theta_l$, %d$^\circ$" % th)
        series(axs[1, 0], d, [r["theta_u_deg"] for r in rs], rs, c, "^", r"$\theta_u$, %d$^\circ$" % th, ls="--")
        series(axs[1, 1], d, [r["theta_macro_deg"] for r in rs], rs, c, "o", r"$\theta_{eq}$ = %d$^\circ$" % th)
        axs[1, 1].axhline(th, color=c, ls=":", lw=1)
    labels = [r"(a) heights $h_l$, $h_u$ / $R_0$", r"(b) $h = h_l + h_u$ / $R_0$",
              r"(c) opening angles $\theta_l$, $\theta_u$ (deg)", r"(d) $\theta = \theta_l + \theta_u$ (deg; dotted: $\theta_{eq}$)"]
    for ax, lab in zip(axs.flat, labels):
        ax.set_xlabel(r"$d/R_0$"); ax.set_title(lab, fontsize=10); ax.grid(alpha=0.3)
    for ax in axs.flat:  # headroom above the data for the legend
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.45 * (hi - lo))
        hollow_legend(ax, runs, fontsize=7, ncol=2, loc="upper center")
    fig.suptitle("Clamped sheet: morphological metrics against thickness (%s meshes)" % ("coarse" if rset == "coarse" else "fine"))
    fig.tight_layout()
    save(fig, "fig4_metrics", rset)


def fig5(rset):
    runs = [r for r in load_runs("micro", rset)]
    write_table("micro", rset, runs, ["theta_micro_deg", "theta_micro_sheet_deg", "theta_macro_deg", "h_l", "h_u"])
    rs = [r for r in runs if r.ok]
    fig, ax = plt.subplots(figsize=(5.5, 5))
    th = [r.arg("theta-eq") for r in rs]
    series(ax, th, [r["theta_micro_deg"] for r in rs], rs, "tab:blue", "o",
           r"$\theta_{micro}$ against the smoothed sheet plane (the constraint's)")
    series(ax, th, [r["theta_micro_sheet_deg"] for r in rs], rs, "tab:red", "s",
           r"$\theta_{micro}$ against the sheet's own triangles")
    ax.plot([20, 160], [20, 160], "k--", lw=1, label=r"$\theta_{micro} = \theta_{eq}$")
    ax.set_xlabel(r"$\theta_{eq}$ (deg)"); ax.set_ylabel(r"$\theta_{micro}$ (deg)")
    ax.set_xlim(20, 160); ax.set_ylim(20, 160); ax.grid(alpha=0.3)
    hollow_legend(ax, runs, loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=8)
    ax.set_title(r"Microscopic contact angle, clamped, $d = 0.02R_0$ (%s meshes)" % ("coarse" if rset == "coarse" else "fine"), fontsize=10)
    save(fig, "fig5_theta_micro", rset)


def iso_run(runs, e):
    for r in runs:
        if abs(r.arg("strain") - e) < 1e-12:
            return r
    return None


def profile_at(run):
    p = read_csv(os.path.join(run.out, "stress_profile.csv"))
    ok = np.isfinite(p["r"]) & (p["triangles"] > 0)
    return p["r"][ok], p["T_rr"][ok], p["T_phiphi"][ok]


def fig6(rset):
    runs = load_runs("isotropic", rset)
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    es = [0, 0.01, 0.02, 0.05]
    for k, e in enumerate(es):
        r = iso_run(runs, e)
        if not (r and r.ok):
            continue
        rr, trr, tpp = profile_at(r)
        c = ("tab:purple", "tab:blue", "tab:green", "tab:orange")[k]
        lab = r"$\epsilon$ = %g%s" % (e, "" if r.equilibrium else " (not at equilibrium)")
        rc = r["contact_radius"]
        for ax, t in ((axs[0], tpp), (axs[1], trr)):
            ax.plot(rr, t, "-", color=c, label=lab, marker=".", ms=3)
            ax.plot([rc], [np.interp(rc, rr, t)], "D", color="red", mfc="red" if r.equilibrium else "none", ms=7)
    axs[0].axhline(0, color="k", lw=0.6)
    axs[0].plot([], [], "D", color="red", label="contact line")
    axs[0].set_ylabel(r"$T_{\varphi\varphi}$ ($\gamma_{lg}$)"); axs[1].set_ylabel(r"$T_{rr}$ ($\gamma_{lg}$)")
    axs[0].set_title(r"(a) azimuthal stress", fontsize=10); axs[1].set_title("(b) radial stress", fontsize=10)
    for ax in axs:
        ax.set_xlabel(r"$r / R_0$"); ax.grid(alpha=0.3); ax.legend(fontsize=8, loc="upper left")
    r10 = iso_run(runs, 0.1)
    if r10 and r10.ok and os.path.exists(os.path.join(r10.out, "sheet_final.vtu")):
        ins = axs[1].inset_axes([0.42, 0.45, 0.56, 0.3])
        cross_section(ins, r10)
        ins.set_title(r"$\epsilon$ = 0.1: cross-section y $\approx$ 0%s" % ("" if r10.equilibrium else " (not eq.)"), fontsize=7)
    fig.suptitle(r"Isotropic stretch, $d = 0.02R_0$, $\theta_{eq} = 90^\circ$ (%s meshes): azimuthally averaged sheet stress"
                 % ("coarse" if rset == "coarse" else "fine"), fontsize=11)
    fig.tight_layout()
    save(fig, "fig6_stress", rset)


def cross_section(ax, run):
    xs, ts, arr = read_vtu(os.path.join(run.out, "sheet_final.vtu"))
    xd, td, _ = read_vtu(os.path.join(run.out, "drop_final.vtu"))
    band = np.abs(xs[:, 1]) < 0.12
    o = np.argsort(xs[band, 0])
    ax.plot(xs[band, 0][o], xs[band, 2][o], "-", color="saddlebrown", lw=1.2, label="sheet")
    bd = np.abs(xd[:, 1]) < 0.12
    ax.plot(xd[bd, 0], xd[bd, 2], ".", color="tab:blue", ms=2, label="droplet")
    ax.set_aspect("equal"); ax.tick_params(labelsize=6)
    ax.set_xlim(-2.3, 2.3)


def fig7(rset):
    runs = load_runs("isotropic", rset)
    write_table("isotropic", rset, runs, ["h_l", "h_u", "h", "theta_l_deg", "theta_u_deg", "theta_micro_deg",
                                          "contact_radius", "focal_length", "hoop_stress_min", "wrinkled"])
    rs = [r for r in runs if r.ok]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    e = [r.arg("strain") for r in rs]
    series(ax, e, [r["focal_length"] for r in rs], rs, "tab:blue", "o", "focal length $f$")
    ax.set_xlabel(r"relative extension $\epsilon$"); ax.set_ylabel(r"$f / R_0$"); ax.grid(alpha=0.3)
    ax.text(0.97, 0.05, r"$\frac{1}{f} = (n-1)\left[\frac{1}{R_1} - \frac{1}{R_2} + \frac{(n-1)h}{n R_1 R_2}\right]$"
            "\n" r"$n$ = 1.46, $R_1 = 1/\kappa_u$, $R_2 = -1/\kappa_l$ (circle fits), $h = h_l + h_u$",
            transform=ax.transAxes, ha="right", va="bottom", fontsize=8,
            bbox=dict(boxstyle="round", fc="white", ec="0.7"))
    fs = [r["focal_length"] for r in rs]
    f0 = [r["focal_length"] for r in rs if r.arg("strain") == 0]
    if fs and f0:
        ax.set_title(r"Focal length against isotropic stretch, $d$ = 0.02, $\theta_{eq}$ = 90$^\circ$ (%s)"
                     "\n" r"f from %.3f to %.3f: (max - min) / f($\epsilon$=0) = %.0f %%"
                     % ("coarse" if rset == "coarse" else "fine", min(fs), max(fs),
                        100 * (max(fs) - min(fs)) / f0[0]), fontsize=9)
    hollow_legend(ax, runs, loc="center right", fontsize=8)
    save(fig, "fig7_focal", rset)


def uni_run(runs, lat, e, grips="clamped", fallback=False):
    """The run of that lateral condition, strain and grips; with fallback the
    clamped-grips run when there is none with those grips."""
    for r in runs:
        if (r.args.get("lateral") == lat and abs(r.arg("strain") - e) < 1e-12 and
                r.args.get("grips", "clamped") == grips):
            return r
    return uni_run(runs, lat, e) if fallback and grips != "clamped" else None


def fig8(rset, grips):
    runs = load_runs("uniaxial", rset)
    es = [0.05, 0.10, 0.15]
    # controlled edges: the grips do not matter (results/README.md), clamped ones drawn
    sel = {(lat, e): uni_run(runs, lat, e, grips if lat == "free" else "clamped", fallback=True)
           for lat in ("controlled", "free") for e in es}
    vmax = 0
    data = {}
    for k, r in sel.items():
        if r and r.ok and os.path.exists(os.path.join(r.out, "sheet_final.vtu")):
            data[k] = read_vtu(os.path.join(r.out, "sheet_final.vtu"))
            vmax = max(vmax, np.abs(data[k][2]["vertical_displacement"]).max())
    fig, axs = plt.subplots(2, 3, figsize=(13, 7.8))
    norm = plt.Normalize(-vmax, vmax)
    for i, lat in enumerate(("controlled", "free")):
        for j, e in enumerate(es):
            ax = axs[i, j]
            r = sel[(lat, e)]
            ax.set_aspect("equal"); ax.set_xlim(-2.5, 2.5); ax.set_ylim(-2.2, 2.2)
            if (lat, e) not in data:
                ax.set_title("%s, e = %g: no run" % (lat, e)); continue
            x, t, arr = data[(lat, e)]
            dz = arr["vertical_displacement"]
            ax.tripcolor(x[:, 0], x[:, 1], t, dz, cmap="coolwarm", norm=norm, shading="gouraud")
            fp = os.path.join(r.out, "footprint.csv")
            if os.path.exists(fp):
                p = read_csv(fp)
                ax.plot(np.append(p["x"], p["x"][0]), np.append(p["y"], p["y"][0]), "k-", lw=1)
            ax.set_title(r"%s lateral edges, $\epsilon$ = %g" "\n" r"%s grips%s" % (
                lat, e, r.args.get("grips", "clamped"), "" if r.equilibrium else ", NOT at equilibrium"), fontsize=9)
            if i == 0 and j == 0:
                ax.annotate("", xy=(2.45, 0), xytext=(1.75, 0), arrowprops=dict(arrowstyle="<->", lw=2))
                ax.text(2.1, 0.15, "stretch", ha="center", fontsize=8)
            ax.tick_params(labelsize=7)
    sm = plt.cm.ScalarMappable(cmap="coolwarm", norm=norm)
    cb = fig.colorbar(sm, ax=axs, shrink=0.7, pad=0.02)
    cb.set_label(r"vertical displacement $\Delta z / R_0$")
    fig.suptitle(r"Uniaxial stretch along x (double arrow), $d = 0.02$, $\theta_{eq} = 90^\circ$, %s meshes; "
                 "black: contact line" % ("coarse" if rset == "coarse" else "fine"), fontsize=11)
    save(fig, "fig8_uniaxial", rset)


def fig9(rset, grips):
    runs = load_runs("uniaxial", rset)
    write_table("uniaxial", rset, runs, ["aspect_ratio", "dtheta_rel", "theta_x_deg", "theta_y_deg", "footprint_dx",
                                         "footprint_dy", "h_l", "h_u", "theta_micro_deg", "contact_radius"])
    fig = plt.figure(figsize=(12, 8))
    gs = fig.add_gridspec(2, 3)
    ref = uni_run(runs, "clamped", 0.0)
    for j, lat in enumerate(("clamped", "controlled", "free")):
        ax = fig.add_subplot(gs[0, j])
        r = uni_run(runs, lat, 0.15, grips, fallback=True)
        for rr, ls, lab in ((ref, "--", r"clamped, $\epsilon$ = 0"),
                            (r, "-", r"%s, $\epsilon$ = 0.15, %s grips" % (lat, r.args.get("grips", "clamped") if r else ""))):
            if rr and rr.ok and os.path.exists(os.path.join(rr.out, "footprint.csv")):
                p = read_csv(os.path.join(rr.out, "footprint.csv"))
                ax.plot(np.append(p["x"], p["x"][0]), np.append(p["y"], p["y"][0]), ls, color=COLORS[lat] if ls == "-" else "k",
                        lw=1.5 if ls == "-" else 1, label=lab + ("" if rr.equilibrium else " (not eq.)"))
        ax.set_aspect("equal"); ax.set_xlim(-1.35, 1.35); ax.set_ylim(-1.35, 1.35); ax.grid(alpha=0.3)
        ax.set_title("(a) %s lateral edges" % lat, fontsize=10); ax.legend(fontsize=7, loc="lower center")
        ax.set_xlabel("x / R0")
    axb = fig.add_subplot(gs[1, 0]); axc = fig.add_subplot(gs[1, 1]); axt = fig.add_subplot(gs[1, 2])
    for lat in ("clamped", "controlled", "free"):
        for g, ls in (("clamped", "-"), ("sliding", "--")):
            rs = [r for r in runs if r.ok and r.args.get("lateral") == lat and r.args.get("grips", "clamped") == g]
            if len(rs) < 2:
                for r in rs:  # a single point: a star
                    point(axb, r.arg("strain"), r["aspect_ratio"], r, COLORS[lat], "*", ms=11)
                    point(axc, r.arg("strain"), r["dtheta_rel"], r, COLORS[lat], "*", ms=11)
                continue
            e = [r.arg("strain") for r in rs]
            lab = lat + ("" if g == "clamped" else ", sliding grips")
            series(axb, e, [r["aspect_ratio"] for r in rs], rs, COLORS[lat], "o" if g == "clamped" else "s", lab, ls=ls)
            series(axc, e, [r["dtheta_rel"] for r in rs], rs, COLORS[lat], "o" if g == "clamped" else "s", lab, ls=ls)
    axb.plot([], [], "*", color="gray", label="sliding grips, e = 0.15")
    axb.axhline(1.06, color="gray", ls=":", lw=1)
    axb.set_ylabel(r"aspect ratio $\Delta x / \Delta y$"); axb.set_title("(b) footprint aspect ratio (dotted: 1.06)", fontsize=10)
    axc.set_ylabel(r"$\Delta\theta / \bar\theta = (\theta_x - \theta_y)/\bar\theta$"); axc.set_title("(c) contact-angle anisotropy", fontsize=10)
    for ax in (axb, axc):
        ax.set_xlabel(r"$\epsilon$"); ax.grid(alpha=0.3)
        hollow_legend(ax, runs, fontsize=8)
    # (d) the equilibrium test itself: which points settled
    axt.axis("off")
    rows = []
    for lat in ("clamped", "controlled", "free"):
        for g in ("clamped", "sliding"):
            r = uni_run(runs, lat, 0.15, g)
            if r and r.ok:
                rows.append([lat, g, "%.3f" % r["aspect_ratio"], "%.3f" % r["dtheta_rel"], "%.2f" % r["t_final"],
                             "yes" if r.equilibrium else "no"])
    if rows:
        tb = axt.table(cellText=rows, colLabels=["lateral", "grips", "dx/dy", "dth/th", "t_final", "equil."],
                       loc="center", fontsize=8)
        tb.auto_set_font_size(False); tb.set_fontsize(8); tb.scale(1, 1.3)
        axt.set_title(r"$\epsilon$ = 0.15, both grips", fontsize=10)
    fig.suptitle(r"Uniaxial stretch, $d = 0.02$, $\theta_{eq} = 90^\circ$, %s meshes; solid: clamped grips, "
                 "dashed/stars: sliding grips" % ("coarse" if rset == "coarse" else "fine"), fontsize=11)
    fig.tight_layout()
    save(fig, "fig9_footprints", rset)


def uniaxial_table(rset):
    """The markdown table of results/README.md: aspect ratio / anisotropy per
    lateral condition, grips and strain (scripts/figures.py uniaxial-table)."""
    runs = load_runs("uniaxial", rset)
    es = [0, 0.025, 0.05, 0.075, 0.1, 0.125, 0.15]
    print("| lateral | grips | " + " | ".join("e = %g" % e for e in es) + " |")
    print("| --- | --- | " + " | ".join("---" for e in es) + " |")
    for lat in ("clamped", "controlled", "free"):
        for g in ("clamped", "sliding"):
            cells = []
            for e in es:
                r = uni_run(runs, lat, e, g)
                if not (r and r.summary):
                    cells.append("")
                elif not r.ok:
                    cells.append("exit %d" % r.rc)
                else:
                    cells.append("%.3f / %.3f%s" % (r["aspect_ratio"], r["dtheta_rel"],
                                                    "" if r.equilibrium else " (t %.0f, not eq.)" % r["t_final"]))
            if any(cells):
                print("| %s | %s | %s |" % (lat, g, " | ".join(cells)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("figure", choices=["fig%d" % i for i in range(1, 10)] + ["uniaxial-table"])
    ap.add_argument("--set", default="coarse", choices=["coarse", "paper"])
    ap.add_argument("--grips", default=os.environ.get("GRIPS", "clamped"), choices=["clamped", "sliding"],
                    help="grips of the uniaxial figures 8 and 9")
    a = ap.parse_args()
    f = globals()[a.figure.replace("-", "_")]
    if a.figure in ("fig8", "fig9"):
        f(a.set, a.grips)
    else:
        f(a.set)


if __name__ == "__main__":
    sys.exit(main())
