"""Benchmark: `subcert verify proofs`, old code against new, side by side, and the outputs compared.

Each run is a fresh interpreter (`python -m subcert.cli verify PROOFS --out DIR [--workers N]`); old and new
runs alternate so that a change in the machine's load hits both alike. Reported per code version: the median
wall time and the median CPU time (user + system of the command and every process it waited for: workers,
checker, pdflatex). The output trees of every run are compared byte for byte, except the "seconds" fields of
the JSON files (the time a search took, the one thing that varies between runs).

"Old" is any source tree given by --old (e.g. a checkout of the branch's fork point); without it only the
new code runs.

    .venv/bin/python bench/bench_verify.py --old OLD_SRC [--repeat 3] [--workers 2] [--proofs proofs]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
NEW_SRC = os.path.join(ROOT, "src")


def _drop_seconds(x):
    if isinstance(x, dict):
        return {k: _drop_seconds(v) for k, v in x.items() if k != "seconds"}
    if isinstance(x, list):
        return [_drop_seconds(v) for v in x]
    return x


def tree(d: str) -> dict[str, bytes]:
    """Every file under d by relative path; JSON files canonical and without "seconds"."""
    out = {}
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            data = open(p, "rb").read()
            if f.endswith(".json"):
                data = json.dumps(_drop_seconds(json.loads(data)), sort_keys=True).encode()
            out[os.path.relpath(p, d)] = data
    return out


def run(src: str, proofs: str, out: str, workers: int | None) -> tuple[float, float, int]:
    """(wall seconds, CPU seconds of the command and its children, exit code)."""
    env = dict(os.environ, PYTHONPATH=src, PYTHONDONTWRITEBYTECODE="1")
    cmd = [sys.executable, "-m", "subcert.cli", "verify", proofs, "--out", out]
    if workers is not None:
        cmd += ["--workers", str(workers)]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if r.returncode not in (0, 1):
        print(r.stderr, file=sys.stderr)
    return wall, cpu, r.returncode


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", help="the old code's src folder (run side by side)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--workers", type=int, default=None, help="--workers of the new code (default: its default)")
    ap.add_argument("--proofs", default="proofs")
    args = ap.parse_args(argv)
    codes = [("new", NEW_SRC, args.workers)] + ([("old", args.old, None)] if args.old else [])
    times: dict[str, list[tuple[float, float]]] = {name: [] for name, _, _ in codes}
    trees: dict[str, dict] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            for name, src, workers in (codes if i % 2 == 0 else codes[::-1]):
                out = os.path.join(tmp, f"{name}-{i}")
                wall, cpu, rc = run(src, args.proofs, out, workers)
                times[name].append((wall, cpu))
                print(f"run {i + 1} {name}: {wall:.1f} s wall, {cpu:.1f} s CPU, exit {rc}", flush=True)
                t = tree(out)
                if name in trees and t != trees[name]:
                    print(f"  {name}: the output differs from its first run", flush=True)
                trees.setdefault(name, t)
    for name, ts in times.items():
        print(f"{name}: median {statistics.median(w for w, _ in ts):.1f} s wall, "
              f"{statistics.median(c for _, c in ts):.1f} s CPU over {len(ts)} runs")
    if "old" in trees:
        a, b = trees["old"], trees["new"]
        diff = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
        print("outputs identical (JSON without seconds)" if not diff else f"outputs differ: {diff[:20]}")
        return 1 if diff else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
