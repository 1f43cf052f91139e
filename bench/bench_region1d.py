"""Benchmark: exact one-parameter criterion regions on the paper's family along omega = 3/1000 (mu3 free).

For n = 1, 2, 3 (C^0..C^2 by ||(1/6 S_n)^L|| < 1) and L = 1, 2, 3: the CPU time of `criterion_region`
(exact algebraic endpoints), median of --repeat runs, next to the plain-SymPy way (solve_univariate_inequality
on the max of sums of Abs; wall time), run once with a time limit, where it finishes at all. The subcert
imported is the one on sys.path: PYTHONPATH=<other tree>/src times another version side by side.

    .venv/bin/python bench/bench_region1d.py [--repeat 3] [--max-L 3] [--sympy-seconds 120] [--skip-sympy]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import statistics
import sys
import time
from fractions import Fraction

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCHEME = os.path.join(ROOT, "proofs", "he2025", "scheme-normalised.toml")


def formula(n: int, L: int):
    from subcert.analysis import analyze
    from subcert.scheme import load_scheme

    s = load_scheme(SCHEME).at({"omega": Fraction(3, 1000)})
    return analyze(s, max_L=L, max_n=n).norm(n, L)


def _sympy_job(n: int, L: int, q):
    import sympy as sp

    f = formula(n, L)
    mu = sp.Symbol("mu3", real=True)
    den = f.den
    from subcert.exact.ratfunc import to_sympy_poly

    D = to_sympy_poly(f.ring, den).subs(sp.Symbol("mu3", real=True), mu)
    sums = [sum(sp.Abs(to_sympy_poly(f.ring, nj)) for nj in c.numerators) / sp.Abs(D) for c in f.classes]
    expr = sp.Max(*sums)
    t = time.perf_counter()
    try:
        res = sp.solve_univariate_inequality(expr < 1, mu, relational=False)
        q.put(("finished", time.perf_counter() - t, str(res)[:200]))
    except Exception as e:  # what plain SymPy does with such inequalities
        q.put(("failed", time.perf_counter() - t, f"{type(e).__name__}: {str(e)[:120]}"))


def sympy_attempt(n: int, L: int, seconds: float):
    q = mp.Queue()
    p = mp.Process(target=_sympy_job, args=(n, L, q))
    p.start()
    p.join(seconds)
    if p.is_alive():
        p.terminate()
        return ("timeout", seconds, "")
    return q.get() if not q.empty() else ("failed", 0.0, "no result")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--max-L", type=int, default=3)
    ap.add_argument("--sympy-seconds", type=float, default=120.0)
    ap.add_argument("--skip-sympy", action="store_true")
    args = ap.parse_args()
    from subcert.analysis.region1d import criterion_region

    total = 0.0
    print(f"{'n':>2} {'L':>2} {'subcert CPU s':>14} {'cells':>6}  region  | SymPy")
    for L in range(1, args.max_L + 1):
        for n in (1, 2, 3):
            f = formula(n, L)
            times, reg = [], None
            for _ in range(args.repeat):
                t = time.process_time()
                reg = criterion_region(f)
                times.append(time.process_time() - t)
            ivs = ", ".join(f"({float(iv.lower):.7f}, {float(iv.upper):.7f})" for iv in reg.intervals)
            sym = ""
            if not args.skip_sympy and L == 1:
                status, secs, what = sympy_attempt(n, L, args.sympy_seconds)
                sym = f"{status} after {secs:.2f} s {what}"
            total += statistics.median(times)
            print(f"{n:>2} {L:>2} {statistics.median(times):>14.3f} {reg.cells:>6}  {ivs} | {sym}", flush=True)
    print(f"total (medians): {total:.3f} CPU s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
