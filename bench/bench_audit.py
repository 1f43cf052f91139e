"""Benchmark: the paper's audit (`subcert audit proofs/he2025/claims.toml`), old code against new, side by side.

Two measurements, each a median over --repeat runs, the old and new runs interleaved so that a change in the
machine's load hits both alike:

* audit: the wall time of the whole command in a fresh interpreter (imports included);
* areas: in one process per code version, the time of the `area_on_window` measurement of the two printed
  regions that are not unions of wedges through the apex (thm-3.1-C1, thm-3.1-C2), after the exact t-regions
  they need are computed and cached (so only the area step is timed).

"Old" is any source tree given by --old (e.g. the main worktree's src); without it only the new code runs.
The JSON outputs of the two codes are compared claim by claim (every verdict and every evidence key except
area_on_window and the seconds a search took must be identical; the areas are printed for both).

The new code's audit runs with its default number of workers (the number of cores) unless --workers N is
given (the old code may not have that option: it gets none).

With --skip-smoothness the audit runs only the claims that are not of kind "smoothness" (`--only` with their
ids): the regions, boundaries, example intervals, Hölder bounds at witnesses and the rest.

    .venv/bin/python bench/bench_audit.py --old /work/main/src [--repeat 5] [--skip-smoothness] [--workers N]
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
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
NEW_SRC = os.path.join(ROOT, "src")
CLAIMS = os.path.join(ROOT, "proofs", "he2025", "claims.toml")
AREA_CLAIMS = ("thm-3.1-C1", "thm-3.1-C2")

# Run under each source tree: times the area step only (the t-regions are computed first, then cached).
AREA_SNIPPET = r"""
import sys, time
from subcert.claims.checks import Context
from subcert.claims.kinds.branches import claim_branches as _branches
from subcert.claims.kinds.region import _box_areas
from subcert.claims.registry import KINDS
from subcert.claims.io import load_claims
cf = load_claims(sys.argv[1], KINDS)
ctx = Context(cf.schemes, cf.designs)
jobs = []
for c in cf.claims:
    if c.id in sys.argv[3:]:
        s = ctx.scheme(c)
        eff = ctx.effective(c.scheme)
        reg, _ = ctx.t_region(c.scheme, int(c.fields["smoothness"]) + 1, int(c.fields["L"]))
        jobs.append((c, s, eff, reg, _branches(c, s.params)))
times = []
for _ in range(int(sys.argv[2])):
    t = time.perf_counter()
    for job in jobs:
        _box_areas(*job)
    times.append(time.perf_counter() - t)
print(" ".join(repr(t) for t in times))
"""


def _env(src: str) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = src
    return env


def _not_smoothness() -> list[str]:
    """The --only arguments selecting every claim of the claims file whose kind is not "smoothness"."""
    import tomllib

    with open(CLAIMS, "rb") as f:
        claims = tomllib.load(f).get("claim", [])
    return ["--only", ",".join(c["id"] for c in claims if c.get("kind") != "smoothness")]


def _audit(src: str, out: str, only: list[str]) -> tuple[float, float]:
    """(wall, cpu) seconds of one audit; the CPU time (user + system of the child) is less sensitive to
    other jobs on a shared machine than the wall time."""
    t, r = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([sys.executable, "-m", "subcert", "audit", CLAIMS, "--json", out, *only], env=_env(src),
                   check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    r2 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.perf_counter() - t, (r2.ru_utime - r.ru_utime) + (r2.ru_stime - r.ru_stime)


def _areas(src: str, repeat: int) -> list[float]:
    r = subprocess.run([sys.executable, "-c", AREA_SNIPPET, CLAIMS, str(repeat), *AREA_CLAIMS], env=_env(src),
                       check=True, capture_output=True, text=True, cwd=ROOT)
    return [float(t) for t in r.stdout.split()]


def _commit(src: str) -> str:
    r = subprocess.run(["git", "-C", src, "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", src, "status", "--porcelain", "--", "."], capture_output=True, text=True)
    return (r.stdout.strip() or "?") + (" (with uncommitted changes)" if dirty.stdout.strip() else "")


def _drop_seconds(x):
    """x without its "seconds" entries (the time a search took: the one field that varies between runs)."""
    if isinstance(x, dict):
        return {k: _drop_seconds(v) for k, v in x.items() if k != "seconds"}
    if isinstance(x, list):
        return [_drop_seconds(v) for v in x]
    return x


def _compare(old_json: str, new_json: str) -> None:
    old, new = (_drop_seconds(json.load(open(p))) for p in (old_json, new_json))
    differ = []
    for a, b in zip(old["claims"], new["claims"]):
        ea, eb = dict(a.get("evidence", {})), dict(b.get("evidence", {}))
        aa, ab = ea.pop("area_on_window", None), eb.pop("area_on_window", None)
        if {**a, "evidence": ea} != {**b, "evidence": eb}:
            differ.append(a["id"])
        if aa != ab and aa and ab:
            for key in ("printed", "certified", "certified_not_printed", "printed_not_certified"):
                print(f"  {a['id']:<12} {key:<22} old [{float(Fraction(aa[key]['lower'])):.9f},"
                      f" {float(Fraction(aa[key]['upper'])):.9f}]  new [{float(Fraction(ab[key]['lower'])):.9f},"
                      f" {float(Fraction(ab[key]['upper'])):.9f}]")
    print("every verdict and every other evidence identical" if not differ else f"DIFFERENT: {differ}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", help="a source tree with the old code (its src directory)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--skip-smoothness", action="store_true", help="audit only the claims not of kind smoothness")
    ap.add_argument("--workers", type=int, help="the new code's audit --workers (default: the command's default)")
    args = ap.parse_args(argv)
    only = _not_smoothness() if args.skip_smoothness else []
    versions = {"new": NEW_SRC} | ({"old": args.old} if args.old else {})
    for name, src in versions.items():
        print(f"{name}: {src} at {_commit(src)}")
    with open("/proc/loadavg") as f:
        print(f"load average at start: {f.read().split()[0]} on {os.cpu_count()} cores")
    tmp = tempfile.mkdtemp(prefix="bench_audit_")
    audit = {name: [] for name in versions}
    for _ in range(args.repeat):
        for name, src in versions.items():
            extra = ["--workers", str(args.workers)] if args.workers and name == "new" else []
            audit[name].append(_audit(src, os.path.join(tmp, f"{name}.json"), only + extra))
    areas = {name: _areas(src, args.repeat) for name, src in versions.items()}
    print(f"{'':<6} {'audit wall [s]':>15} {'min':>7} {'max':>7} | {'audit cpu [s]':>14} {'min':>7} {'max':>7} |"
          f" {'areas [s]':>10} {'min':>8} {'max':>8}   (medians)")
    med = {}
    for name in versions:
        wall, cpu, r = [t[0] for t in audit[name]], [t[1] for t in audit[name]], areas[name]
        med[name] = (statistics.median(wall), statistics.median(cpu), statistics.median(r))
        print(f"{name:<6} {med[name][0]:>15.2f} {min(wall):>7.2f} {max(wall):>7.2f} | {med[name][1]:>14.2f}"
              f" {min(cpu):>7.2f} {max(cpu):>7.2f} | {med[name][2]:>10.4f} {min(r):>8.4f} {max(r):>8.4f}")
    if args.old:
        o, n = med["old"], med["new"]
        print(f"speed-up: audit wall x{o[0] / n[0]:.2f}, audit cpu x{o[1] / n[1]:.2f}, areas x{o[2] / n[2]:.0f}")
        _compare(os.path.join(tmp, "old.json"), os.path.join(tmp, "new.json"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
