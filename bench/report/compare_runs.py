"""Means over seeds of two sets of photonfarm_bench runs (progress.csv), side by side:
relMSE and the 4x4- and 16x16-block errors at the pass counts asked, with the ratio of
the means and the range of the per-seed ratios (seeds paired by sorted directory name).
The block errors of one run are noisy (a 256x256 image has 256 blocks of 16x16), so
compare several seeds.

  python3 bench/report/compare_runs.py '/tmp/before-*' '/tmp/after-*' [--passes 4,16]
"""

import argparse
import csv
import glob
import os
import statistics

METRICS = (("relMse", "relMSE"), ("relMseBlocks4", "4x4 blocks"), ("relMseBlocks16", "16x16 blocks"))


def load(pattern):
    runs = []
    for d in sorted(glob.glob(pattern)):
        path = os.path.join(d, "progress.csv")
        if os.path.exists(path):
            runs.append({(r["scene"], int(r["pass"])): r for r in csv.DictReader(open(path))})
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--passes", default="4,16")
    args = ap.parse_args()
    before, after = load(args.before), load(args.after)
    n = min(len(before), len(after))
    if n == 0:
        raise SystemExit("no progress.csv under both patterns")
    passes = [int(p) for p in args.passes.split(",")]
    scenes = sorted({k[0] for k in before[0]})
    print("| scene | passes | metric | before | after | after / before |")
    print("| --- | --- | --- | --- | --- | --- |")
    for scene in scenes:
        for p in passes:
            if (scene, p) not in before[0]:
                continue
            for key, name in METRICS:
                a = [float(run[(scene, p)][key]) for run in before[:n]]
                b = [float(run[(scene, p)][key]) for run in after[:n]]
                ratios = [y / x for x, y in zip(a, b)]
                print(f"| {scene} | {p} | {name} | {statistics.mean(a):.2e} | {statistics.mean(b):.2e} | "
                      f"{statistics.mean(b) / statistics.mean(a):.2f} (per seed {min(ratios):.2f}-{max(ratios):.2f},"
                      f" n={n}) |")


if __name__ == "__main__":
    main()
