"""Benchmark: what validating a claims file before any computation costs, against loading its schemes alone.

    schemes only   load_scheme() of every [[scheme]] file the claims file names (what any audit must do)
    load_claims    the whole reader: the schemes (confined, capped) plus every claim against its kind's schema,
                   including the σ_m multiplicities the smoothness ranges need

Medians over repeated runs, measured side by side in one process. Usage:
    .venv/bin/python bench/bench_claims_load.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
FILES = [os.path.join(ROOT, "proofs", "he2025", "claims.toml"), os.path.join(ROOT, "proofs", "literature", "claims.toml")]


def median_seconds(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    from subcert.claims.checks import KINDS
    from subcert.claims.io import load_claims
    from subcert.scheme import load_scheme

    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    print(f"{'claims file':<34} {'claims':>6} {'schemes only':>14} {'load_claims':>13}")
    for path in FILES:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
        folder = os.path.dirname(path)
        schemes = [os.path.join(folder, s["file"]) for s in data.get("scheme", [])]
        t_s = median_seconds(lambda: [load_scheme(p) for p in schemes], args.repeat)
        t_c = median_seconds(lambda: load_claims(path, KINDS), args.repeat)
        print(f"{os.path.relpath(path, ROOT):<34} {len(data['claim']):>6} {t_s * 1000:>11.1f} ms {t_c * 1000:>10.1f} ms")


if __name__ == "__main__":
    main()
