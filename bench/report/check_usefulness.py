#!/usr/bin/env python3
"""progress.csv's usefulness and caustic-estimate columns (issue 32), checked on a run.

    check_usefulness.py PHOTONFARM_BENCH OUTDIR

Renders the sun room (a guided sun, a glass sphere: both maps, the caustic one by
SPPM) at 48x36 for 4 passes and checks each checkpoint's row: no usefulness before a
pass was counted (pass 1), then globalUsefulPerEmitted and causticUsefulPerEmitted in
(0, 1]; causticEstimateMs equal to stages.csv's "render: estimate caustic" at that
pass and within estimateMs; causticEstimateShare equal to it over the pass stages' sum.
"""
import csv
import math
import os
import subprocess
import sys

PASS_GROUPS = ["traceMs", "buildMs", "estimateMs", "eyeMs", "shadowMs", "otherMs"]


def main():
    bench, out = sys.argv[1], sys.argv[2]
    subprocess.run([bench, "--scenes", "sun_room", "--width", "48", "--height", "36", "--passes", "4",
                    "--builders", "counting", "--estimators", "auto", "--out", out], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "progress.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "stages.csv"), newline="") as f:
        caustic = {int(r["pass"]): float(r["ms"]) for r in csv.DictReader(f) if r["stage"] == "render: estimate caustic"}
    failures = []

    def expect(ok, what):
        if not ok:
            failures.append(what)

    expect([int(r["pass"]) for r in rows] == [1, 2, 4], f"checkpoints {[r['pass'] for r in rows]}")
    for r in rows:
        p = int(r["pass"])
        g, c = float(r["globalUsefulPerEmitted"]), float(r["causticUsefulPerEmitted"])
        if p == 1:
            expect(math.isnan(g) and math.isnan(c), f"pass 1: usefulness {g}, {c} before any pass was counted")
        else:
            expect(0 < g <= 1, f"pass {p}: globalUsefulPerEmitted {g}")
            expect(0 < c <= 1, f"pass {p}: causticUsefulPerEmitted {c}")
        ms, share = float(r["causticEstimateMs"]), float(r["causticEstimateShare"])
        expect(p in caustic and math.isclose(ms, caustic[p], rel_tol=1e-4),
               f"pass {p}: causticEstimateMs {ms}, stages.csv {caustic.get(p)}")
        expect(0 < ms <= float(r["estimateMs"]) * (1 + 1e-5), f"pass {p}: causticEstimateMs {ms} of {r['estimateMs']}")
        total = sum(float(r[k]) for k in PASS_GROUPS)
        expect(math.isclose(share, ms / total, rel_tol=1e-4), f"pass {p}: causticEstimateShare {share}, {ms}/{total}")
    for f in failures:
        print("check_usefulness:", f)
    print(f"check_usefulness: {len(rows)} rows, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
