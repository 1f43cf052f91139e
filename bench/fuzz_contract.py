"""How often does bad input break the contract? A seeded fuzz driver, run against any checkout.

Generates N inputs (scheme files from a small grammar with the known dangerous pieces, and command-line
options with hostile values), runs `python -m subcert ...` on each in a subprocess with a timeout, and
counts:
  ok        exit 0 (a legal input answered)
  exit2     exit 2 with exactly one line `subcert: error: ...` (a bad input refused properly)
  ugly2     exit 2 but not one clean line (a usage block, several lines)
  internal  "internal error" or a traceback (exit 3 or 1 with a traceback)
  signal    killed by a signal (GMP's SIGABRT, SIGFPE, SIGSEGV)
  hang      past the timeout
The same seed gives the same inputs whatever code runs them, so two checkouts compare side by side:

    PYTHONPATH=/path/to/checkout-a/src python bench/fuzz_contract.py --n 200 --seed 1
    PYTHONPATH=/path/to/checkout-b/src python bench/fuzz_contract.py --n 200 --seed 1

Run from the repository root (the corpus files are read from proofs/literature).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from collections import Counter

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DLG = os.path.join(HERE, "proofs", "literature", "dyn-levin-gregory-4point-family.toml")
CHAIKIN = os.path.join(HERE, "proofs", "literature", "chaikin.toml")

ATOMS = ["z", "w", "1", "2", "1/2", "0.25", "3e-2", "0", "(1+z)", "(z-1)", "w^2", "2^1000", "1" * 5000,
         "1e1001", "１", "ǅ", "sqrt(2)", "sqrt(-1)", "z^-1", "(1+z)^1000", "(1+z)^300", "x", "", "1e99999999",
         "((2^1000)^1000)", "((2^1000)^1000)^1000", "z^((2^1000)^1000)"]
VALUES = ["-1", "0", "1", "2", "-1:1", "1:-1", ":", "", "nan", "inf", "-inf", "1e400", "1" * 100_000, "１",
          "w=0", "w=-1/8:1/4", "w=1:0", "w", "=", "0,1,2", "1,1", "1/0", "sqrt(-1)", "/dev/null", "/proc/x/y",
          "/dev/full", "-", "1000", "-5"]
OPTIONS = {"analyze": ["--at", "--max-L", "--max-n", "--cert"],
           "region": ["--smoothness", "--L", "--at", "--window", "--workers", "--max-seconds", "--cert", "--plot"],
           "regularity": ["--at", "--max-length", "--max-seconds"],
           "report": ["--at", "--max-L", "--steps", "--tables", "--figures"]}


def expression(r: random.Random, depth: int = 3) -> str:
    if depth == 0 or r.randrange(4) == 0:
        return r.choice(ATOMS)
    a, b = expression(r, depth - 1), expression(r, depth - 1)
    kind = r.randrange(5)
    if kind == 0:
        return f"({a})^{r.choice(['2', '3', '-1', '1000', '0'])}"
    if kind == 1:
        return f"{a} {r.choice('+-*/')} {b}"
    if kind == 2:
        return "*".join([f"({a})"] * r.randrange(1, 200))
    if kind == 3:
        n = r.randrange(0, 200)
        return "(" * n + a + ")" * n
    return a + r.choice(["+", "^", "**", " ", "(", "^1000"]) + b


def scheme_text(r: random.Random) -> str:
    arity = r.choice(["2", "3", "1", "65", "1000000", '"2"'])
    params = r.choice(['["w"]', "[]", '["ǅ"]', '["w", "w"]'])
    sym = expression(r).replace("\\", "").replace('"', "")
    return f'name = "f"\narity = {arity}\nparameters = {params}\nsymbol = "{sym}"\n'


def one_input(r: random.Random, tmp: str, i: int) -> list[str]:
    """argv for one run (files it names are written under ``tmp``)."""
    if r.randrange(2):
        path = os.path.join(tmp, f"s{i}.toml")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(scheme_text(r))
        return ["analyze", path]
    command = r.choice(sorted(OPTIONS))
    argv = [command, DLG if command != "report" else CHAIKIN]
    for _ in range(r.randrange(0, 4)):
        argv += [r.choice(OPTIONS[command]), r.choice(VALUES)]
    if command == "region" and "--smoothness" not in argv:
        argv += ["--smoothness", r.choice(["0", "1", "0,1", "-1"])]
    if command == "regularity":
        argv += ["--max-seconds", "2", "--max-length", "4"]
    if command == "report" and "--tables" not in argv and "--figures" not in argv:
        argv += ["--tables", os.path.join(tmp, f"t{i}")]
    return argv


def classify(argv: list[str], timeout: float, cwd: str) -> str:
    try:  # in a scratch folder: a generated value may be a relative output path
        p = subprocess.run([sys.executable, "-m", "subcert", *argv], capture_output=True, text=True,
                           timeout=timeout, errors="replace", cwd=cwd)
    except subprocess.TimeoutExpired:
        return "hang"
    err = p.stderr
    if p.returncode < 0:
        return "signal"
    if "internal error" in err or "Traceback" in err:
        return "internal"
    if p.returncode == 2:
        return "exit2" if err.startswith("subcert: error: ") and err.count("\n") == 1 else "ugly2"
    return "ok" if p.returncode == 0 else f"exit{p.returncode}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--show", type=int, default=3, help="print this many argv of each bad outcome")
    ap.add_argument("--log", help="write one JSON line per input (index, outcome, argv) to LOG, to compare runs")
    args = ap.parse_args()
    r = random.Random(args.seed)
    counts: Counter = Counter()
    examples: dict[str, list] = {}
    t0 = time.perf_counter()
    log = open(args.log, "w", encoding="utf-8") if args.log else None
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.n):
            argv = one_input(r, tmp, i)
            kind = classify(argv, args.timeout, tmp)
            counts[kind] += 1
            if log:
                text = open(argv[1], encoding="utf-8").read() if argv[1].startswith(tmp) else ""
                log.write(json.dumps({"i": i, "kind": kind, "argv": [a[:80] for a in argv[2:]],
                                      "file": text[:300]}, ensure_ascii=False) + "\n")
            if kind not in ("ok", "exit2") and len(examples.setdefault(kind, [])) < args.show:
                shown = [a if len(a) < 80 else a[:77] + "..." for a in argv]
                if argv[0] == "analyze" and len(argv) == 2 and argv[1].endswith(".toml"):
                    with open(argv[1], encoding="utf-8") as fh:
                        shown.append(fh.read()[:200])
                examples[kind].append(shown)
    if log:
        log.close()
    order = ["ok", "exit2", "ugly2", "internal", "signal", "hang"]
    row = {k: counts.get(k, 0) for k in order} | {k: v for k, v in counts.items() if k not in order}
    print(json.dumps({"n": args.n, "seed": args.seed, "seconds": round(time.perf_counter() - t0, 1), **row}))
    for kind, ex in examples.items():
        for e in ex:
            print(f"  {kind}: {e!r}"[:400])


if __name__ == "__main__":
    main()
