"""Benchmark: the exact two-parameter region (CAD, region2d_exact), optionally against the box branch-and-bound.

The He–Xue–Zhong–Qi six-ary family (proofs/he2025/scheme-normalised.toml), parameters (omega, mu3), the
criterion ‖(1/m S_n)^L‖∞ < 1 for n = 1, 2, 3 (C^0, C^1, C^2) and L = 1, 2, 3, on the windows [0, 1]^2 and
[−10, 10]^2 (the second contains the point (−2, 75/64) where every boundary line meets). For each case: the
median wall time and the median CPU time (process time) of exact_region over --repeat runs, with the size of
its decomposition (columns, sectors, polynomials of the final basis, boundary curves); with --boxes also the
wall time of branch_and_bound (one worker) until the undecided area is below --target of the window (or the
minimal width is reached), its undecided fraction, and whether the two agree at the corners and centres of
the decided boxes (region.agreement); with --phases also the CPU seconds of each phase of the last run
(stage 1, the per-class decompositions, the merges, the stacks) and its number of resultants. A case whose
first run exceeds --max-case-seconds is run once only. L = 3 takes tens of CPU seconds per case (use
--repeat 1).

    .venv/bin/python bench/bench_region2d_exact.py [--L 1,2] [--n 1,2,3] [--window unit,wide] [--repeat 5]
        [--boxes] [--target 1/1000] [--min-width 1/4096] [--phases]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from fractions import Fraction

from subcert.analysis import analyze
from subcert.analysis.region_boxes import branch_and_bound
from subcert.analysis.region2d_exact import exact_region
from subcert.analysis.region import agreement
from subcert.scheme import load_scheme

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCHEME = os.path.join(ROOT, "proofs", "he2025", "scheme-normalised.toml")
WINDOWS = {"unit": ((Fraction(0), Fraction(1)), (Fraction(0), Fraction(1))),
           "wide": ((Fraction(-10), Fraction(10)), (Fraction(-10), Fraction(10)))}


def _ints(s: str) -> list[int]:
    return [int(v) for v in s.split(",") if v]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--L", default="1,2")
    ap.add_argument("--n", default="1,2,3")
    ap.add_argument("--window", default="unit,wide")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--max-case-seconds", type=float, default=60.0)
    ap.add_argument("--boxes", action="store_true", help="also run the box branch-and-bound and compare")
    ap.add_argument("--target", default="1/1000")
    ap.add_argument("--min-width", default="1/4096")
    ap.add_argument("--max-seconds", type=float, default=300.0)
    ap.add_argument("--phases", action="store_true", help="also print the CPU seconds of each phase")
    args = ap.parse_args(argv)

    scheme = load_scheme(SCHEME)
    print(f"{'case':<18} {'wall [s]':>9} {'cpu [s]':>9} {'runs':>4} {'cols':>5} {'sectors':>8} {'polys':>6}"
          f" {'stage1':>6} {'bound':>5}"
          + (f" | {'boxes [s]':>10} {'undecided':>10} {'agree':>5}" if args.boxes else ""))
    for L in _ints(args.L):
        for n in _ints(args.n):
            f = analyze(scheme, max_L=L, max_n=n).norm(n, L)
            for wname in args.window.split(","):
                box = WINDOWS[wname]
                walls, cpus = [], []
                for _ in range(args.repeat):
                    t, c = time.perf_counter(), time.process_time()
                    r = exact_region(f, box)
                    walls.append(time.perf_counter() - t)
                    cpus.append(time.process_time() - c)
                    if walls[0] > args.max_case_seconds:
                        break
                d = r.as_dict()["counts"]
                line = (f"{f'n={n} L={L} {wname}':<18} {statistics.median(walls):>9.3f} {statistics.median(cpus):>9.3f}"
                        f" {len(walls):>4} {d['columns']:>5} {d['sectors']:>8} {d['polynomials']:>6}"
                        f" {d['stage1_polynomials']:>6} {len(r.boundary_polynomials()):>5}")
                if args.boxes:
                    t = time.perf_counter()
                    bb = branch_and_bound(f, box, min_width=Fraction(args.min_width), max_seconds=args.max_seconds,
                                          target_undecided=Fraction(args.target))
                    tb = time.perf_counter() - t
                    agree = agreement(r, bb)["agree"]
                    line += (f" | {tb:>10.3f} {float(bb.undecided_fraction()):>10.2e} {str(agree):>5}"
                             + (" (partial)" if bb.partial else ""))
                print(line, flush=True)
                if args.phases:
                    print("    phases [cpu s]: " + ", ".join(f"{k} {v:.2f}" for k, v in r.phases.items())
                          + f"; resultants {d['resultants']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
