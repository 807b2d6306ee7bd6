"""Tables and plots of one benchmark run: reads progress.csv, rates.csv, run.json (from
photonfarm_bench) and peer.csv, peer.json (from bench/peer/render_mitsuba.py, when the
peer ran) in a results folder and writes there

  summary.md        time to reach relMSE 0.1, 0.01, 0.001 per scene x configuration
                    (photonfarm and Mitsuba), photonfarm's time over Mitsuba's at equal
                    error per scene, what the peer cannot render, and the stage rates
  plots/<scene>.png/.svg   time (log) against relMSE (log), one line per configuration,
  plots/all_scenes.png/.svg photonfarm and Mitsuba on the same axes

Standard library only, plus matplotlib for the plots (skipped with a message without it).
Times at an error level are interpolated linearly in log(time)-log(error) between the
two measurements around it; a level reached at the first measurement reads "<= t".

  python3 bench/report/summarize.py bench/results
"""

import csv
import json
import math
import os
import sys

LEVELS = [0.1, 0.01, 0.001]


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return float("nan")
    return v


def series(rows, key):
    """{(scene, name): [(seconds, relMse), ...] sorted by time} for rows with an error."""
    out = {}
    for r in rows:
        t, e = num(r["seconds"]), num(r["relMse"])
        if not (t > 0 and e > 0 and math.isfinite(e)):
            continue
        out.setdefault((r["scene"], r[key]), []).append((t, e))
    for v in out.values():
        v.sort()
    return out


def time_to(points, level):
    """(seconds, exact) when `points` first reach relMSE <= level; (None, _) if never."""
    prev = None
    for t, e in points:
        if e <= level:
            if prev is None:
                return t, False  # reached by the first measurement: an upper bound
            t0, e0 = prev
            if e0 <= e or e0 <= 0:
                return t, True
            a = (math.log(level) - math.log(e0)) / (math.log(e) - math.log(e0))
            return math.exp(math.log(t0) + a * (math.log(t) - math.log(t0))), True
        prev = (t, e)
    return None, False


def fmt_time(t, exact=True):
    if t is None:
        return "not reached"
    s = f"{t:.3g} s"
    return s if exact else "≤ " + s


def best_time(curves, scene, level):
    """Fastest (time, name, exact) over the curves of one scene at `level`."""
    best = None
    for (sc, name), pts in curves.items():
        if sc != scene:
            continue
        t, exact = time_to(pts, level)
        if t is not None and (best is None or t < best[0]):
            best = (t, name, exact)
    return best


def common_error(pf_pts, peer_pts):
    """The lowest error both curves reach, raised by 5% so that configurations that
    end within a few percent of each other (exact builders give equal images) all
    count as reaching it (None if the curves do not overlap)."""
    if not pf_pts or not peer_pts:
        return None
    return 1.05 * max(min(e for _, e in pf_pts), min(e for _, e in peer_pts))


def time_table(lines, curves, label, notes):
    lines.append(f"| scene | {label} | " + " | ".join(f"t(relMSE ≤ {l:g})" for l in LEVELS) +
                 " | final relMSE | note |")
    lines.append("|---|---|" + "---|" * len(LEVELS) + "---|---|")
    for (scene, name), pts in sorted(curves.items()):
        cells = [fmt_time(*time_to(pts, l)) for l in LEVELS]
        lines.append(f"| {scene} | {name} | " + " | ".join(cells) + f" | {pts[-1][1]:.3g} after {pts[-1][0]:.3g} s"
                     f" | {notes.get((scene, name), '')} |")


def ratio_cell(a, b):
    """photonfarm's time over the peer's; a time reached at a first measurement is an
    upper bound, which makes the ratio a bound or leaves it unknown."""
    if not a or not b:
        return "—"
    r = f"{a[0] / b[0]:.3g}"
    if a[2] and b[2]:
        return r
    if not a[2] and not b[2]:
        return "— (both at first measurement)"
    return ("≤ " if not a[2] else "≥ ") + r


def ratio_table(lines, pf, peer, peer_cannot, scenes):
    lines.append("| scene | level | photonfarm (fastest config) | Mitsuba (fastest integrator) | "
                 "photonfarm / Mitsuba | note |")
    lines.append("|---|---|---|---|---|---|")
    for scene in scenes:
        pf_best = {l: best_time(pf, scene, l) for l in LEVELS}
        peer_best = {l: best_time(peer, scene, l) for l in LEVELS}
        # The lowest error both reached, from the best curve of each.
        pf_pts = min((p for (s, _), p in pf.items() if s == scene), key=lambda p: p[-1][1], default=None)
        peer_pts = min((p for (s, _), p in peer.items() if s == scene), key=lambda p: p[-1][1], default=None)
        common = common_error(pf_pts, peer_pts)
        levels = list(LEVELS) + ([common] if common and common not in LEVELS else [])
        note = peer_cannot.get(scene, "")
        for l in levels:
            a = pf_best.get(l) if l in LEVELS else best_time(pf, scene, l)
            b = peer_best.get(l) if l in LEVELS else best_time(peer, scene, l)
            if a is None and b is None:
                continue
            ra = f"{fmt_time(a[0], a[2])} ({a[1]})" if a else "not reached"
            rb = f"{fmt_time(b[0], b[2])} ({b[1]})" if b else "not reached"
            ratio = ratio_cell(a, b) if not note else "— (peer incomplete)"
            tag = f"{l:.3g}" + (" (lowest common)" if l not in LEVELS else "")
            lines.append(f"| {scene} | {tag} | {ra} | {rb} | {ratio} | {note} |")


def less_floor(curves, floors):
    """The curves of scenes whose reference has a known noise floor, with the floor
    taken off each error: for independent errors the relMSE measured against a noisy
    reference is about the true relMSE plus the reference's own, so this estimates the
    true error (a value at or under 0 reads as the floor's size: the reference cannot
    say more)."""
    out = {}
    for (scene, name), pts in curves.items():
        f = floors.get(scene)
        if f is None or not f > 0:
            continue
        out[(scene, name)] = [(t, max(e - f, 0.05 * f)) for t, e in pts]
    return out


def floor_table(lines, pf, peer, floors):
    """Times to each level of the estimated true error (less_floor), photonfarm and the
    peer side by side: what the plain tables cannot show below the reference's floor."""
    lines.append("| scene | reference floor | configuration | " +
                 " | ".join(f"t(true relMSE ≤ {l:g})" for l in LEVELS) + " | final, less the floor |")
    lines.append("|---|---|---|" + "---|" * len(LEVELS) + "---|")
    for label, curves in (("photonfarm", less_floor(pf, floors)), ("Mitsuba", less_floor(peer, floors))):
        for (scene, name), pts in sorted(curves.items()):
            cells = [fmt_time(*time_to(pts, l)) for l in LEVELS]
            last = pts[-1][1]
            final = f"{last:.3g}" if last > 0.05 * floors[scene] else f"under {0.05 * floors[scene]:.2g}"
            lines.append(f"| {scene} | {floors[scene]:.2g} | {label} {name} | " + " | ".join(cells) +
                         f" | {final} after {pts[-1][0]:.3g} s |")


def rates_table(lines, rates):
    lines.append("| scene | builder | estimator | pixels | photons/pass | traced photons/s | built photons/s | "
                 "estimate queries/s | eye rays/s | shadow rays/s |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    for r in rates:
        q = f"{num(r['queriesPerSMin']):.3g}–{num(r['queriesPerSMax']):.3g}"
        lines.append(f"| {r['scene']} | {r['builder']} | {r['estimator']} | {r['width']}×{r['height']} | "
                     f"{r['photonsPerPass']} | {num(r['photonsTracedPerS']):.3g} | {num(r['photonsBuiltPerS']):.3g} | "
                     f"{q} | {num(r['eyeRaysPerS']):.3g} | {num(r['shadowRaysPerS']):.3g} |")


def plot(folder, pf, peer, peer_cannot, scenes, title):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("summarize: matplotlib not installed: no plots (pip install matplotlib)", file=sys.stderr)
        return []
    os.makedirs(os.path.join(folder, "plots"), exist_ok=True)
    colors = {"knn": "tab:blue", "radius": "tab:orange", "progressive": "tab:green"}
    styles = {"bitonic": "-", "stencil": "--", "counting": ":"}

    def draw(ax, scene):
        for (sc, name), pts in sorted(pf.items()):
            if sc != scene:
                continue
            builder, estimator = name.split("/")
            ax.plot([p[0] for p in pts], [p[1] for p in pts], styles.get(builder, "-"), marker=".",
                    color=colors.get(estimator, "gray"), label=f"photonfarm {name}")
        for (sc, name), pts in sorted(peer.items()):
            if sc != scene:
                continue
            cannot = peer_cannot.get((scene, name))
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "-" if name.endswith("path") else "-.",
                    marker="x", color="black" if name.endswith("path") else "dimgray",
                    label=name + (" (cannot: " + cannot.split(" (")[0] + ")" if cannot else ""))
        for l in LEVELS:
            ax.axhline(l, color="lightgray", lw=0.6, zorder=0)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("relMSE")
        ax.set_title(scene)
        ax.grid(True, which="major", alpha=0.3)

    written = []
    for scene in scenes:
        fig, ax = plt.subplots(figsize=(7.5, 5))
        draw(ax, scene)
        ax.legend(fontsize=6.5, loc="best")
        fig.suptitle(title, fontsize=8)
        fig.tight_layout()
        for ext in ("png", "svg"):
            path = os.path.join(folder, "plots", f"{scene}.{ext}")
            fig.savefig(path, dpi=110)
            written.append(path)
        plt.close(fig)
    cols = min(3, len(scenes))
    rows = (len(scenes) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.9 * rows), squeeze=False)
    for i, scene in enumerate(scenes):
        draw(axes[i // cols][i % cols], scene)
    for j in range(len(scenes), rows * cols):
        axes[j // cols][j % cols].axis("off")
    handles, labels = axes[0][0].get_legend_handles_labels()
    seen = dict(zip(labels, handles))
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen.keys()), loc="lower center", ncol=4, fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout(rect=(0, 0.12, 1, 0.97))
    for ext in ("png", "svg"):
        path = os.path.join(folder, "plots", f"all_scenes.{ext}")
        fig.savefig(path, dpi=100)
        written.append(path)
    plt.close(fig)
    return written


def main(folder):
    progress = read_csv(os.path.join(folder, "progress.csv"))
    if not progress:
        sys.exit(f"summarize: no {os.path.join(folder, 'progress.csv')}")
    peer_rows = read_csv(os.path.join(folder, "peer.csv"))
    rates = read_csv(os.path.join(folder, "rates.csv"))
    run = json.load(open(os.path.join(folder, "run.json")))
    peer_info = json.load(open(os.path.join(folder, "peer.json"))) if os.path.exists(
        os.path.join(folder, "peer.json")) else None
    pf = series(progress, "config")
    peer = series(peer_rows, "renderer")
    scenes = [s["scene"] for s in run["scenes"]]
    peer_cannot = {}
    for r in peer_rows:
        if r["cannot"]:
            peer_cannot[(r["scene"], r["renderer"])] = r["cannot"]
    scene_cannot = {}
    for (scene, name), c in peer_cannot.items():
        scene_cannot.setdefault(scene, []).append(f"{name} cannot render {c}")
    scene_cannot = {k: "; ".join(sorted(v)) for k, v in scene_cannot.items()}

    c = run["config"]
    device = run["device"]["renderer"]
    source_file = os.path.join(folder, "source.txt")
    source = open(source_file).read().strip() if os.path.exists(source_file) else "unknown"
    caustic = f" + {c['causticPhotons']} caustic" if c.get("causticPhotons") else ""
    title = (f"{'quick' if c['quick'] else 'full'} run, {c['width']}×{c['height']}, {c['photons']}{caustic} photons a pass, "
             f"photonfarm on {device}" + (f"; Mitsuba {peer_info['mitsuba']} {peer_info['variant']}" if peer_info
                                         else ""))
    lines = [f"# Benchmark summary", "", title, "",
             f"photonfarm commit {source}: {c['passes']} passes, checkpoints {c['checkpoints']}, seed {c['seed']}; "
             f"caustic photons ({c.get('causticPhotons', '?')} a pass) are traced only in scenes with mirrors or glass; "
             f"run took {run['seconds']:.3g} s; failed checks: {run['failures']}; "
             f"load average {run.get('loadAverage', {}).get('start', float('nan')):.2f} at the start, "
             f"{run.get('loadAverage', {}).get('end', float('nan')):.2f} at the end on {run.get('cores', '?')} cores "
             "(above the core count, other work shared the machine and inflated the times).", ""]
    def short(source):  # paths from the repository root, wherever it was checked out
        i = source.find("bench/references/")
        return source[i:] if i >= 0 else source

    refs = {s["scene"]: f"{s['reference']}: {short(s['referenceSource'])}" for s in run["scenes"]}
    lines += ["## References", "", "| scene | reference |", "|---|---|"]
    lines += [f"| {s} | {refs[s]} |" for s in scenes]
    lines += ["", "## Time to reach an error: photonfarm", ""]
    # Photon-map searches that spent a budget (KNN_MAX_EXAMINED, KNN_MAX_CELLS) keep a
    # partial estimate: counted, never silent (issue 11).
    truncated = {}
    for r in progress:
        n = num(r.get("truncatedSearches"))
        if n > 0:
            truncated[(r["scene"], r["config"])] = n  # rows are in pass order: the last wins
    time_table(lines, pf, "builder/estimator",
               {k: f"{n:.3g} searches truncated by a budget" for k, n in truncated.items()})
    if peer:
        lines += ["", f"## Time to reach an error: Mitsuba {peer_info['mitsuba']} ({peer_info['variant']})", ""]
        time_table(lines, peer, "integrator", {k: "cannot render " + v for k, v in peer_cannot.items()})
        lines += ["", "## photonfarm's time over Mitsuba's at equal error", "",
                  "Fastest photonfarm configuration against the fastest Mitsuba integrator at each level; "
                  "below 1 photonfarm is faster. Where Mitsuba cannot render an effect of the scene its "
                  "curve flattens at the missing energy: no ratio is given, and the note says which effect. "
                  "\"lowest common\" is 1.05 × the lowest error both reached.", ""]
        ratio_table(lines, pf, peer, scene_cannot, scenes)
        for scene, info in sorted(peer_info.get("scenes", {}).items()):
            u = info.get("unitCheck")
            if u:
                lines += ["", f"Unit check ({scene}): Mitsuba's centre 2×2 pixels {u['mitsubaCentre']:.5f}, the "
                          f"analytic reference's {u.get('referenceCentre', float('nan')):.5f} (both averaged over "
                          f"the pixels), the analytic value at the spot {u['expectedRadiance']}."]
    floors = {sc["scene"]: sc["referenceNoise"] for sc in run["scenes"]
              if isinstance(sc.get("referenceNoise"), (int, float)) and sc["referenceNoise"] > 0}
    if floors:
        lines += ["", "## Time to reach an error, less the reference's noise floor", "",
                  "An independent reference has noise of its own (its sidecar's `noiseEstimate`, from two "
                  "independent halves). For independent errors, relMSE measured against it ≈ true relMSE + the "
                  "reference's, so below the floor the tables above cannot tell renders apart. Here the floor "
                  "is taken off every measurement of photonfarm and Mitsuba alike (an estimate of the true "
                  "error; it is only as good as the floor's estimate, so levels within about 20% of the floor "
                  "are uncertain).", ""]
        floor_table(lines, pf, peer, floors)
    if not peer:
        lines += ["", "## Peer", "", "Mitsuba did not run in this run (see bench/README.md: bench/run "
                  "--install-peer).", ""]
    lines += ["", "## Stage rates (final checkpoint)", "",
              f"Stage clock: {rates[0]['stageClock'] if rates else '?'}. Estimate queries are a range "
              "(shadow rays ≤ queries ≤ eye rays, per map; bench/stage_rates.h).", ""]
    rates_table(lines, rates)
    written = plot(folder, pf, peer, peer_cannot, scenes, title)
    if written:
        lines += ["", "## Plots", ""] + [f"![{os.path.basename(p)}](plots/{os.path.basename(p)})"
                                         for p in written if p.endswith("all_scenes.png")]
    with open(os.path.join(folder, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"summarize: wrote {os.path.join(folder, 'summary.md')}" +
          (f" and {len(written)} plot files" if written else ""))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "results"))
