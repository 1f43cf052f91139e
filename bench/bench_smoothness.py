"""Benchmark: true smoothness regions (analysis/smoothness.py) and the Hölder engine at scale.

Regions (tolerance 1e-4 of the window): the Dyn–Levin–Gregory 4-point family, C^1 for w in [1/50, 1/4];
the Dyn–Floater–Hormann dual 4-point family (proofs/dfh2005), C^2 for w in [1/100, 1/30]; the paper's
six-ary family at omega = 3/1000, C^2 for mu3 in [0.3725, 0.3745]. Points: `regularity` on the
Dubuc–Deslauriers 12-, 16- and 20-point schemes (bench/schemes/), certified width. Prints the median time
of --repeat runs side by side with the target, the regions' ends and the number of certified pieces.

    .venv/bin/python bench/bench_smoothness.py [--repeat 3] [--only NAME]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from fractions import Fraction as F

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))


def regions():
    from subcert.scheme import load_scheme

    lit = os.path.join(ROOT, "proofs", "literature")
    return [
        ("DLG C^1 w in [1/50, 1/4]", load_scheme(os.path.join(lit, "dyn-levin-gregory-4point-family.toml")),
         1, (F(1, 50), F(1, 4)), {}, 30.0),
        ("DFH C^2 w in [1/100, 1/30]", load_scheme(os.path.join(ROOT, "proofs", "dfh2005", "scheme.toml")),
         2, (F(1, 100), F(1, 30)), {}, 30.0),
        ("seed omega=3/1000 C^2 mu3 in [0.3725, 0.3745]",
         load_scheme(os.path.join(ROOT, "proofs", "he2025", "scheme-normalised.toml")),
         2, (F(3725, 10000), F(3745, 10000)), {"omega": F(3, 1000)}, 60.0),
    ]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", help="run only the rows whose name contains this text")
    args = ap.parse_args()
    from subcert.analysis.regularity import holder_exponent
    from subcert.analysis.smoothness import smoothness_region
    from subcert.scheme import load_scheme

    print(f"{'region':46} {'median s':>9} {'target s':>9} {'pieces':>7}  proved / refuted / undecided")
    for name, scheme, n, window, at, target in regions():
        if args.only and args.only not in name:
            continue
        times = []
        for _ in range(args.repeat):
            t0 = time.process_time()
            r = smoothness_region(scheme, n, window, at=at, max_seconds=2 * target)
            times.append(time.process_time() - t0)

        def fmt(ivs):
            return " ".join(f"[{float(a):.8f}, {float(b):.8f}]" for a, b in ivs) or "-"

        print(f"{name:46} {statistics.median(times):9.2f} {target:9.0f} {len(r.pieces):7d}  "
              f"{fmt(r.proved)} / {fmt(r.refuted)} / {fmt(r.undecided)}" + ("  PARTIAL" if r.partial else ""))
    print(f"{'regularity':46} {'median s':>9} {'target s':>9} {'width':>9}  lower / upper / method")
    for pts in (12, 16, 20):
        name = f"Dubuc-Deslauriers {pts}-point"
        if args.only and args.only not in name:
            continue
        s = load_scheme(os.path.join(ROOT, "bench", "schemes", f"dubuc-deslauriers-{pts}point.toml"))
        times = []
        for _ in range(args.repeat):
            t0 = time.process_time()
            h = holder_exponent(s, max_seconds=10)
            times.append(time.process_time() - t0)
        print(f"{name:46} {statistics.median(times):9.2f} {10:9.0f} {h.width:9.2e}  "
              f"{h.lower_float:.9f} / {h.upper_float:.9f} / {h.method}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
