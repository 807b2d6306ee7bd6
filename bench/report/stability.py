"""The stability table of one photonfarm_stability run (issue 4, item 6): reads
stability.csv and run.json in a results folder, writes stability.md (one row per hard
case: its error against the unscaled or analytic answer, and whether it met its bound).
Standard library only.

  python3 bench/report/stability.py bench/results-stability
"""

import csv
import json
import math
import os
import sys


def g(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return s
    return "—" if not math.isfinite(v) else f"{v:.3g}"


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    d = argv[1]
    path = os.path.join(d, "stability.csv")
    if not os.path.exists(path):
        print(f"stability.py: no {path}", file=sys.stderr)
        return 1
    rows = list(csv.DictReader(open(path, newline="")))
    run = json.load(open(os.path.join(d, "run.json"))) if os.path.exists(os.path.join(d, "run.json")) else {}
    load = run.get("loadAverage", {})
    lines = ["# Stability: the hard cases against their answers (photonfarm_stability)", "",
             f"Device: {run.get('device', '?')}; {run.get('width')}×{run.get('height')}, {run.get('passes')} passes, "
             f"{run.get('photons')} photons a pass, counting builder; {g(run.get('seconds'))} s; load average "
             f"{g(load.get('start'))} → {g(load.get('end'))}.", "",
             "| group | case | compared with | expected mean | mean ratio | relMSE | outside the peak: pixels left out, "
             "mean ratio, relMSE | against unscaled: mean ratio, relMSE | non-finite | bound on abs(mean ratio − 1) | "
             "bound on relMSE | ok |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        bound = g(r["maxMeanDeviation"])
        lines.append(f"| {r['group']} | {r['case']} | {r['reference']} | {g(r['expectedMean'])} | "
                     f"{g(r['meanRatio'])} | {g(r['relMse'])} | {int(float(r['peakPixelsLeftOut']))}, "
                     f"{g(r['meanRatioOutsidePeak'])}, {g(r['relMseOutsidePeak'])} | "
                     f"{g(r['meanRatioToUnscaled']) + ', ' + g(r['relMseToUnscaled']) if r['unscaled'] else ''} | {int(float(r['nonFinitePixels']))} px, "
                     f"{int(float(r['nonFiniteSamples']))} samples | {bound} | {g(r.get('maxRelMse', ''))} | {r['ok']} |")
    out = "\n".join(lines) + "\n"
    with open(os.path.join(d, "stability.md"), "w") as f:
        f.write(out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
