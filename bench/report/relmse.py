"""relMSE and mean ratio of rendered EXRs against a reference, over the pixels finite in
both (the reference's NaN mask), as photonfarm_bench measures them; for whole processes
timed from outside (bench/README.md). Reads EXR through mitsuba's Bitmap (the peer's
Python, build-bench/peer-venv or any with mitsuba and numpy).

  python bench/report/relmse.py bench/references/256/caustic_ring.exr out.exr [more.exr ...]
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_references import compare, read_exr  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    ref = read_exr(sys.argv[1])
    for path in sys.argv[2:]:
        rel, ratio, _ = compare(read_exr(path), ref)
        print(f"{path}: relMSE {rel:.3g}, mean ratio {ratio:.4f}")


if __name__ == "__main__":
    main()
