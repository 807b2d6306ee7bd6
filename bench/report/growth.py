"""How cost grows: fits and plots of one photonfarm_sweep run (issue 4, item 7), and
the Embree yardstick beside it (item 5) when bench/peer/embree_rays.py ran.

Reads sweep.csv (and embree.csv, run.json, embree.json) in a sweep folder and writes
  growth.md                 per axis x configuration x stage: the exponent k of
                            time ~ x^k fitted on a log-log scale over all points and over
                            the top three, beside the expected exponent; the Embree table
                            and, on the triangle axis, the memory columns' exponents
  growth.csv                the same fits, one row each
  plots/growth_<axis>.png/.svg  time per pass and per stage against the axis (log-log),
                            the fitted exponent in the legend
Standard library only, plus matplotlib for the plots (--no-plots, or without it, skips them).

The expected exponents are the asymptotic ones of the algorithms (DESIGN.md): a photon
costs the same to trace whatever the count (1); the counting builder is a counting sort
(1); the bitonic builder is n log^2 n, whose log-log slope at n is 1 + 2/ln n; each
estimate reads about k photons, the radius following the density (0); an eye ray
costs the same whatever the photons (0) and grows with pixels (1); a BVH traversal
grows like log n (slope 1/ln n) and the binned SAH build like n log n (1 + 1/ln n),
n the geometric mean of the axis's triangle counts. Fixed costs a pass (dispatches,
glFinish on llvmpipe) flatten the small end, so "top 3" is the figure to read.

  python3 bench/report/growth.py bench/results-sweep [--no-plots]
"""

import csv
import json
import math
import os
import sys

AXES = {"photons": "photonsPerPass", "pixels": "pixels", "triangles": "triangles"}
AXIS_LABEL = {"photons": "photons emitted a pass", "pixels": "pixels", "triangles": "triangles"}
STAGES = [("passMs", "pass (wall)"), ("traceMs", "trace photons"), ("buildMs", "build map"),
          ("estimateMs", "estimate"), ("eyeIntersectMs", "eye intersect"), ("eyeMs", "eye (all)"),
          ("shadowMs", "shadow rays"), ("bvhBuildMs", "BVH build (CPU, once)")]


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def fit(points):
    """Least-squares slope of log(y) against log(x); None with fewer than 2 points."""
    pts = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def geo_mean(xs):
    xs = [x for x in xs if x > 0]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else float("nan")


def expected(axis, builder, estimator, stage, xs):
    """(value, why) of the expected exponent, or (None, why) where none is claimed."""
    n = geo_mean(xs)
    log_slope = 1.0 / math.log(n) if n > 1 else 0.0
    if axis == "photons":
        if stage == "traceMs":
            return 1.0, "n"
        if stage == "buildMs":
            if builder == "bitonic":
                return 1.0 + 2.0 * log_slope, "n log^2 n"
            return 1.0, "n" if builder == "counting" else "n (routing passes)"
        if stage == "estimateMs":
            return 0.0, "k photons a query"
        if stage in ("eyeIntersectMs", "eyeMs", "shadowMs", "bvhBuildMs"):
            return 0.0, "no photon in it"
        if stage == "passMs":
            return 1.0, "trace + build at large n"
    if axis == "pixels":
        if stage in ("eyeIntersectMs", "eyeMs", "shadowMs", "estimateMs", "passMs"):
            return 1.0, "per pixel"
        if stage in ("traceMs", "buildMs", "bvhBuildMs"):
            return 0.0, "no pixel in it"
    if axis == "triangles":
        if stage == "bvhBuildMs":
            return 1.0 + log_slope, "n log n"
        if stage in ("eyeIntersectMs", "shadowMs", "traceMs"):
            return log_slope, "log n traversal"
        if stage in ("eyeMs", "passMs"):
            return log_slope, "log n (traversal share)"
        if stage in ("buildMs", "estimateMs"):
            return 0.0, "no triangle in it"
    return None, ""


def fits(rows):
    out = []
    for axis, key in AXES.items():
        mine = [r for r in rows if r["axis"] == axis]
        configs = sorted({(r["builder"], r["estimator"]) for r in mine})
        for builder, estimator in configs:
            pts_rows = sorted((r for r in mine if (r["builder"], r["estimator"]) == (builder, estimator)),
                              key=lambda r: num(r[key]))
            xs = [num(r[key]) for r in pts_rows]
            for stage, label in STAGES:
                if stage == "bvhBuildMs" and axis != "triangles":
                    continue  # built once, from the same triangles on the other axes
                pts = [(num(r[key]), num(r[stage])) for r in pts_rows]
                pts = [p for p in pts if p[1] > 0]
                if len(pts) < 2:
                    continue
                exp, why = expected(axis, builder, estimator, stage, xs)
                out.append({"axis": axis, "builder": builder, "estimator": estimator, "stage": stage,
                            "label": label, "points": len(pts), "fitAll": fit(pts), "fitTop3": fit(pts[-3:]),
                            "expected": exp, "expectedWhy": why, "xMin": pts[0][0], "xMax": pts[-1][0],
                            "msMin": pts[0][1], "msMax": pts[-1][1], "series": pts})
    return out


MEMORY = [("plannedDeviceMB", "device memory planned (MiB)"), ("maxRssMB", "peak resident, process (MiB)"),
          ("deviceBytesPerTriangle", "device bytes a triangle")]


def memory_table(rows):
    """The memory columns against triangles (sweeps before issue 17 have none)."""
    mine = sorted((r for r in rows if r["axis"] == "triangles" and r.get("plannedDeviceMB")),
                  key=lambda r: num(r["triangles"]))
    if len(mine) < 2:
        return []
    lines = ["Memory against triangles (expected k = 1 for the totals, 0 a triangle):", "",
             "| quantity | range | smallest → largest | k, all points | k, top 3 |", "|---|---|---|---|---|"]
    for col, label in MEMORY:
        pts = [(num(r["triangles"]), num(r[col])) for r in mine if num(r[col]) > 0]
        if len(pts) < 2:
            continue
        lines.append(f"| {label} | {g(pts[0][0])} – {g(pts[-1][0])} | {g(pts[0][1])} → {g(pts[-1][1])} | "
                     f"{fmt(fit(pts))} | {fmt(fit(pts[-3:]))} |")
    return lines


def fmt(v, digits=2):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    return f"{v:.{digits}f}"


def g(v):
    return "—" if v is None or not math.isfinite(v) else f"{v:.3g}"


def flag(f):
    """'**worse**' when the top-3 slope exceeds the expected one by more than 0.25."""
    if f["expected"] is None or f["fitTop3"] is None:
        return ""
    return " **worse than expected**" if f["fitTop3"] > f["expected"] + 0.25 else ""


def embree_table(sweep_dir):
    rows = read_csv(os.path.join(sweep_dir, "embree.csv"))
    if not rows:
        return ["Embree: not measured (bench/peer/embree_rays.py did not run; `bench/run --sweep` runs it "
                "when the peer venv imports embreex)."]
    meta = {}
    if os.path.exists(os.path.join(sweep_dir, "embree.json")):
        meta = json.load(open(os.path.join(sweep_dir, "embree.json")))
    lines = [f"### photonfarm's rays/s as a fraction of Embree's (embreex {meta.get('embreex', '?')}, "
             f"{meta.get('processes', '?')} processes, single-ray rtcIntersect1/rtcOccluded1; Embree's best of "
             f"{meta.get('repeats', '?')} repeats, photonfarm's best timed pass of its 'render: intersect' and "
             f"'render: shadow rays' stages)", "",
             "| triangles | image | camera rays: Embree / photonfarm rays/s | fraction | shadow rays: Embree / "
             "photonfarm rays/s | fraction |", "|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: num(r["triangles"])):
        lines.append(f"| {int(num(r['triangles']))} | {r['width']}×{r['height']} | {g(num(r['primaryRaysPerS']))} / "
                     f"{g(num(r['photonfarmBestEyeRaysPerS']))} | **{g(num(r['eyeFraction']))}** | "
                     f"{g(num(r['shadowRaysPerS']))} / {g(num(r['photonfarmBestShadowRaysPerS']))} | "
                     f"**{g(num(r['shadowFraction']))}** |")
    return lines


def plot(sweep_dir, fitted):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("growth.py: matplotlib not importable, no plots")
        return
    os.makedirs(os.path.join(sweep_dir, "plots"), exist_ok=True)
    for axis in AXES:
        mine = [f for f in fitted if f["axis"] == axis]
        if not mine:
            continue
        configs = sorted({(f["builder"], f["estimator"]) for f in mine})
        cols = min(2, len(configs))
        rows_ = (len(configs) + cols - 1) // cols
        fig, axes = plt.subplots(rows_, cols, figsize=(7 * cols, 5 * rows_), squeeze=False)
        for ax, (builder, estimator) in zip(axes.flat, configs):
            for f in (f for f in mine if (f["builder"], f["estimator"]) == (builder, estimator)):
                xs, ys = zip(*f["series"])
                exp = "" if f["expected"] is None else f", expected {fmt(f['expected'])}"
                style = "--" if f["stage"] in ("passMs", "bvhBuildMs") else "-"
                ax.loglog(xs, ys, style, marker="o",
                          label=f"{f['label']}: k = {fmt(f['fitTop3'])} (top 3), {fmt(f['fitAll'])} (all){exp}")
            ax.set_xlabel(AXIS_LABEL[axis])
            ax.set_ylabel("ms a pass (BVH build: ms once)")
            ax.set_title(f"{axis}: {builder} / {estimator}")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        for ax in list(axes.flat)[len(configs):]:
            ax.axis("off")
        fig.tight_layout()
        for ext in ("png", "svg"):
            fig.savefig(os.path.join(sweep_dir, "plots", f"growth_{axis}.{ext}"), dpi=110)
        plt.close(fig)


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        print(__doc__)
        return 2
    sweep_dir = args[0]
    rows = read_csv(os.path.join(sweep_dir, "sweep.csv"))
    if not rows:
        print(f"growth.py: no rows in {sweep_dir}/sweep.csv", file=sys.stderr)
        return 1
    fitted = fits(rows)
    if not fitted:
        print("growth.py: no axis has two points with a time", file=sys.stderr)
        return 1
    run = {}
    if os.path.exists(os.path.join(sweep_dir, "run.json")):
        run = json.load(open(os.path.join(sweep_dir, "run.json")))
    with open(os.path.join(sweep_dir, "growth.csv"), "w", newline="") as f:
        keys = [k for k in fitted[0] if k != "series"]
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in fitted:
            w.writerow({k: r[k] for k in keys})
    load = run.get("loadAverage", {})
    lines = ["# How cost grows (photonfarm_sweep)", "",
             f"Device: {run.get('device', '?')}; {run.get('cores', '?')} cores; {run.get('seconds', float('nan')):.0f} s; "
             f"load average {load.get('start', float('nan')):.2f} at the start, {load.get('end', float('nan')):.2f} "
             f"at the end. Times are per pass, averaged over {int(run.get('passes', 0)) - 1} pass(es) after the "
             "first (BVH build: once a render)." + (" " + run["note"] if run.get("note") else ""), "",
             "| axis | configuration | stage | range | ms a pass (smallest → largest) | k, all points | k, top 3 | "
             "expected |", "|---|---|---|---|---|---|---|---|"]
    for f in fitted:
        lines.append(f"| {f['axis']} | {f['builder']}/{f['estimator']} | {f['label']} | {g(f['xMin'])} – "
                     f"{g(f['xMax'])} | {g(f['msMin'])} → {g(f['msMax'])} | {fmt(f['fitAll'])} | "
                     f"{fmt(f['fitTop3'])}{flag(f)} | {fmt(f['expected'])} ({f['expectedWhy']}) |")
    lines += [""] + memory_table(rows) + [""] + embree_table(sweep_dir) + [""]
    with open(os.path.join(sweep_dir, "growth.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    if "--no-plots" not in argv:
        plot(sweep_dir, fitted)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
