"""Benchmark: true smoothness regions (analysis/smoothness.py) and the Hölder engine at scale.

Regions (tolerance 1e-4 of the window): the Dyn–Levin–Gregory 4-point family, C^1 for w in [1/50, 1/4];
the Dyn–Floater–Hormann dual 4-point family (proofs/dfh2005), C^2 for w in [1/100, 1/30]; the paper's
six-ary family at omega = 3/1000, C^2 for mu3 in [0.3725, 0.3745]. Points: `regularity` on the
Dubuc–Deslauriers 12-, 16- and 20-point schemes (bench/schemes/), certified width. Prints the median time
of --repeat runs side by side with the target, the regions' ends and the number of certified pieces.

Claims: the regions of the six `smoothness` claims of proofs/he2025/claims.toml, smoothness_region called
with the arguments the audit passes (recorded from one audit of those claims), each run with warm=False
(a float scan at every bisection centre) and with the default warm start, side by side: median CPU
seconds, full scans per run, and whether the two regions (proved / refuted / undecided intervals) agree.
The scan cache is emptied before every run, so repeats measure the same work.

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


def claim_regions():
    """[(claim id, args, kwargs)]: what the audit of proofs/he2025/claims.toml passes to smoothness_region for
    each smoothness claim (recorded from an audit of those claims alone)."""
    import tomllib

    from subcert.claims import smoothness as claims_smoothness
    from subcert.claims.audit import run_audit

    path = os.path.join(ROOT, "proofs", "he2025", "claims.toml")
    with open(path, "rb") as fh:
        ids = [c["id"] for c in tomllib.load(fh)["claim"] if c.get("kind") == "smoothness"]
    calls = []
    real = claims_smoothness.smoothness_region

    def record(*args, **kwargs):
        calls.append((args, kwargs))
        return real(*args, **kwargs)

    claims_smoothness.smoothness_region = record
    try:
        run_audit(path, only=ids)
    finally:
        claims_smoothness.smoothness_region = real
    return [(cid, a, k) for cid, (a, k) in zip(ids, calls)]


def bench_claims(repeat: int, only: str | None) -> None:
    from subcert.analysis.regularity import search
    from subcert.analysis.smoothness import smoothness_region

    scans = [0]
    real = search._scan_uncached

    def counted(*a, **k):
        scans[0] += 1
        return real(*a, **k)

    search._scan_uncached = counted
    print(f"{'he2025 smoothness claim':46} {'scan s':>8} {'warm s':>8} {'scans':>11} {'pieces':>9}  same region")
    total = {False: [], True: []}
    try:
        for cid, args, kwargs in claim_regions():
            if only and only not in cid:
                continue
            times, runs = {False: [], True: []}, {}
            for _ in range(repeat):
                for warm in (False, True):
                    search._CACHE.clear()
                    scans[0] = 0
                    t0 = time.process_time()
                    r = smoothness_region(*args, **kwargs, warm=warm)
                    times[warm].append(time.process_time() - t0)
                    runs[warm] = (r, scans[0])
            (r0, s0), (r1, s1) = runs[False], runs[True]
            same = (r0.proved, r0.refuted, r0.undecided) == (r1.proved, r1.refuted, r1.undecided)
            for w in (False, True):
                total[w].append(statistics.median(times[w]))
            print(f"{cid:46} {statistics.median(times[False]):8.2f} {statistics.median(times[True]):8.2f} "
                  f"{s0:5d} {s1:5d} {len(r0.pieces):4d} {len(r1.pieces):4d}  {'yes' if same else 'NO'}")
        if total[True]:
            print(f"{'total of the medians':46} {sum(total[False]):8.2f} {sum(total[True]):8.2f}")
    finally:
        search._scan_uncached = real


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", help="run only the rows whose name contains this text")
    ap.add_argument("--claims-only", action="store_true", help="only the he2025 claims' regions")
    args = ap.parse_args()
    bench_claims(args.repeat, args.only)
    if args.claims_only:
        return 0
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
