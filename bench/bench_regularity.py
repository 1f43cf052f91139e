"""Benchmark: certified Hölder exponents (analysis/regularity/).

Schemes: the paper's six-ary family (proofs/he2025/scheme-normalised.toml) at omega = 3/1000,
mu3 = 3734/10000 (the paper's C^2 point; not a pole: 48 + 99 omega + 128 mu3 != 0 and
-400 + 1152 mu3 + 475 omega != 0), Dubuc–Deslauriers 6-point, and the Dyn–Levin–Gregory 4-point family at
w = 1/32 (an irrational joint spectral radius: invariant polytope with a margin). Prints the median time of
--repeat runs, the certified interval, its width and the method; every certificate is re-verified by the
fractions-only checker of tests/test_regularity.py unless --no-check.

    .venv/bin/python bench/bench_regularity.py [--repeat 5] [--max-seconds 10] [--no-check]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from fractions import Fraction

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))
sys.path.insert(0, ROOT)


def schemes():
    from subcert.scheme import load_scheme

    he = load_scheme(os.path.join(ROOT, "proofs", "he2025", "scheme-normalised.toml"))
    lit = os.path.join(ROOT, "proofs", "literature")
    return [
        ("he2025 omega=3/1000 mu3=3734/10000",
         he.at({"omega": Fraction(3, 1000), "mu3": Fraction(3734, 10000)})),
        ("Dubuc-Deslauriers 6-point", load_scheme(os.path.join(lit, "dubuc-deslauriers-6point.toml"))),
        ("DLG 4-point w=1/32", load_scheme(os.path.join(lit, "dyn-levin-gregory-4point-family.toml")).at({"w": Fraction(1, 32)})),
    ]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--max-seconds", type=float, default=10.0)
    ap.add_argument("--no-check", action="store_true")
    args = ap.parse_args()
    from subcert.analysis.regularity import holder_exponent

    check = None
    if not args.no_check:
        from tests.test_regularity import check_certificate as check
    print(f"{'scheme':38} {'median s':>9} {'lower':>13} {'upper':>13} {'width':>9}  method / exact")
    for name, s in schemes():
        times = []
        for _ in range(args.repeat):
            t = time.perf_counter()
            r = holder_exponent(s, max_seconds=args.max_seconds)
            times.append(time.perf_counter() - t)
        if check:
            check(r.certificate, r)
        width = float(r.upper - r.lower) if r.upper is not None else float("inf")
        extra = f"alpha = {r.exact}" if r.exact else ""
        flag = " PARTIAL: " + r.reason if r.partial else ""
        print(f"{name:38} {statistics.median(times):9.3f} {r.lower_float:13.9f} {r.upper_float:13.9f} "
              f"{width:9.2e}  {r.method} {extra}{flag}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
