"""Benchmark: `subcert region` for C^0, C^1, C^2 at L = 1 along omega = 3/1000, against its plain-SymPy peer.

Both sides are whole processes, run alternately (ours, peer, ours, peer, ...) after one untimed run of each:

  ours  python -c 'from subcert.cli import main; ...' region proofs/he2025/scheme-normalised.toml
            --smoothness 0,1,2 --L 1 --at omega=3/1000       (what the `subcert` console script runs)
  peer  python bench/sympy_region_peer.py                     (the same three regions, SymPy alone: the
                                                              piecewise split; --peer-method inequality times
                                                              solve_univariate_inequality instead, minutes)

Each run's wall time (perf_counter around the process) and CPU time (user + system of the child, from
getrusage) are recorded; the medians (and the least CPU time, the least disturbed by other load) and the
ratios peer / ours of the medians are printed. The untimed runs also check that the peer's regions are
subcert's, exactly (sympy_region_peer.py --check on subcert's --json output), and print where the peer's
time goes (--time).

Python writes its bytecode caches by default, and the children run so (PYTHONDONTWRITEBYTECODE is removed
from their environment; the untimed runs write the caches): `--no-bytecode-cache` makes our side compile
subcert's sources at every run instead (a copy of the source tree without caches, PYTHONDONTWRITEBYTECODE=1:
a fresh checkout where caches are not written), while the standard library's, python-flint's and SymPy's
installed caches are read as always. `--breakdown` also prints the
CPU time of our process by phase (interpreter start, python-flint import, subcert imports, the command),
medians over fresh processes. The subcert timed is the one under --src (default: this checkout's src/);
`--baseline-src DIR` times another one too, in the same alternation (before/after under the same load).

    .venv/bin/python bench/bench_region_peer.py [--repeat 7] [--breakdown] [--src DIR] [--baseline-src DIR]
        [--peer-method M]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PEER = os.path.join(ROOT, "bench", "sympy_region_peer.py")
ARGS = ["region", "proofs/he2025/scheme-normalised.toml", "--smoothness", "0,1,2", "--L", "1", "--at", "omega=3/1000"]
OURS = "import sys; from subcert.cli import main; sys.exit(main())"

PHASES = r"""
import sys, time, io, contextlib, json
t0 = time.process_time()
import flint
t1 = time.process_time()
import subcert.cli, subcert.commands.region
t2 = time.process_time()
with contextlib.redirect_stdout(io.StringIO()):
    code = subcert.cli.main(sys.argv[1:])
t3 = time.process_time()
print(json.dumps([t0, t1 - t0, t2 - t1, t3 - t2, code]))
"""


def child_env(src: str, bytecode_cache: bool, scratch: str) -> dict:
    """The children's environment with ``src`` first on the path; without the bytecode cache, ``src`` is copied
    (without its __pycache__ folders) into the folder ``scratch`` and no cache is written."""
    env = dict(os.environ)
    if bytecode_cache:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    else:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        copy = os.path.join(scratch, f"src{len(os.listdir(scratch))}")
        shutil.copytree(src, copy, ignore=shutil.ignore_patterns("__pycache__"))
        src = copy
    env["PYTHONPATH"] = src
    return env


def timed(cmd: list[str], env: dict) -> tuple[float, float, str]:
    """(wall seconds, CPU seconds of the child, stdout) of one whole process; exits on a failure."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd[:3])} ... failed ({done.returncode}): {done.stderr.strip()[-500:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def breakdown(env: dict, repeat: int) -> None:
    rows = []
    for _ in range(repeat):
        _, cpu, out = timed([sys.executable, "-c", PHASES, *ARGS], env)
        rows.append(json.loads(out.strip().splitlines()[-1])[:4] + [cpu])
    bare = [timed([sys.executable, "-c", "pass"], env)[1] for _ in range(repeat)]
    med = [statistics.median(r[i] for r in rows) for i in range(5)]
    print(f"our process by phase (CPU ms, medians of {repeat} fresh processes):")
    print(f"  whole process (getrusage)              {1000 * med[4]:7.1f}")
    print(f"  python -c pass (interpreter + site)     {1000 * statistics.median(bare):7.1f}")
    print(f"  up to the first line of the probe      {1000 * med[0]:7.1f}")
    print(f"  import flint                           {1000 * med[1]:7.1f}")
    print(f"  import subcert.cli, commands.region    {1000 * med[2]:7.1f}")
    print(f"  the command (parse, load, 3 regions)   {1000 * med[3]:7.1f}")
    print(f"  the rest (exit, teardown)              {1000 * (med[4] - med[0] - med[1] - med[2] - med[3]):7.1f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=7, help="timed runs of each side (at least 5)")
    ap.add_argument("--src", default=os.path.join(ROOT, "src"), help="the subcert source tree to time")
    ap.add_argument("--baseline-src", help="another subcert source tree, timed in the same alternation")
    ap.add_argument("--no-bytecode-cache", action="store_true", help="our side compiles subcert's sources every run")
    ap.add_argument("--breakdown", action="store_true", help="also our process's CPU time by phase")
    ap.add_argument("--peer-method", choices=("split", "inequality"), default="split",
                    help="the peer's way to solve the inequalities (default: split, the faster)")
    args = ap.parse_args()
    if args.repeat < 5:
        ap.error("--repeat must be at least 5")
    scratch = tempfile.mkdtemp(prefix="bench-region-peer-")
    try:
        return _run(args, scratch)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _run(args, scratch: str) -> int:
    env = child_env(os.path.abspath(args.src), not args.no_bytecode_cache, scratch)
    ours = [sys.executable, "-c", OURS, *ARGS]
    peer = [sys.executable, PEER, "--method", args.peer_method]

    # untimed: caches written, and the peer's regions compared with subcert's exactly
    _, _, js = timed(ours + ["--json"], env)
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as fh:
        fh.write(js)
    try:
        done = subprocess.run(peer + ["--check", fh.name, "--time"], cwd=ROOT, env=env, capture_output=True,
                              text=True)
    finally:
        os.unlink(fh.name)
    same = done.returncode == 0
    lines = done.stdout.strip().splitlines()
    print("exact comparison of the three regions:", "the same ends" if same else "DIFFERENT")
    print("\n".join("  " + line for line in lines[-3:]))
    print("the peer's CPU time (one untimed run, --time):")
    print("\n".join("  " + line.strip("[]") for line in lines if "CPU s" in line))

    sides = [("ours", ours, env), ("peer", peer, env)]
    names = {"ours": "subcert region", "peer": "SymPy peer", "base": "baseline src"}
    if args.baseline_src:
        base_env = child_env(os.path.abspath(args.baseline_src), not args.no_bytecode_cache, scratch)
        timed(ours, base_env)  # untimed: its caches written
        sides.insert(1, ("base", ours, base_env))
    labels = {name: names[name] for name, _, _ in sides}
    walls = {name: [] for name, _, _ in sides}
    cpus = {name: [] for name, _, _ in sides}
    for _ in range(args.repeat):
        for name, cmd, e in sides:
            w, c, _ = timed(cmd, e)
            walls[name].append(w)
            cpus[name].append(c)
    med = {k: (statistics.median(walls[k]), statistics.median(cpus[k])) for k in walls}
    cache = "subcert compiled at every run" if args.no_bytecode_cache else "bytecode cache (Python's default)"
    print(f"whole processes, medians of {args.repeat} alternate runs, {cache}:")
    for k, label in labels.items():
        print(f"  {label:15s} wall {med[k][0]:7.3f} s   CPU {med[k][1]:7.3f} s   (least CPU {min(cpus[k]):.3f} s;"
              f" runs: {', '.join(f'{c:.3f}' for c in cpus[k])})")
    for k in [k for k in ("ours", "base") if k in med]:
        print(f"  ratio peer / {labels[k]}: wall {med['peer'][0] / med[k][0]:5.1f}x   "
              f"CPU {med['peer'][1] / med[k][1]:5.1f}x")
    if args.breakdown:
        breakdown(env, max(args.repeat, 9))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
