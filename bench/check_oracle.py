"""Oracle for refactoring the trusted checker: its answers on genuine and mutated certificates, recorded once and
compared after every change.

    .venv/bin/python bench/check_oracle.py generate [--certs DIR] [--out DIR] [--per-cert 5] [--per-kind 8]
                                                   [--seed 2026] [--src OTHER/src]
    .venv/bin/python bench/check_oracle.py compare [--out DIR] [--src OTHER/src]

``generate`` writes a fixed, seeded set of mutants of every certificate under CERTS (default /work/certs-baseline,
a copy of the proofs/ tree with reports/*/certificates/*.cert.json, as `make verify` writes them) into OUT
(default /work/kernel-mutants) and records, in OUT/baseline.json, what the checker of this tree (or of --src, e.g.
an exported older commit) answers:
``python -m subcert.certify.check --root CERTS --json`` on all genuine certificates at once, and on each genuine
and mutated certificate alone (exit status, stdout, stderr), and ``verify`` of each without the root and without
stopping at the first failing step (every step's answer, nothing bound). ``compare`` asks the checker of this tree (or of
--src) the same questions and prints every answer that is not byte-identical; exit 1 when there is one.

Mutations (each mutant has exactly one): an integer moved by ±1 or doubled, a rational string changed (numerator
±1, negated, its reciprocal), a verdict / role / relation word replaced by another of its kind, a list entry
dropped, duplicated or two entries swapped, a key dropped, an unknown key added. The target is a uniformly drawn
step (or, rarely, the header), then a uniformly drawn node inside it; then, for every top-level step kind, --per-kind
mutants inside steps of that kind, so the rare kinds are exercised too.

The checks run in one child process per tree (``subcert.certify.check.main`` called per file, stdout and stderr
captured), so the measurement does not import this tree's package into the oracle itself.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import random
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CERTS = "/work/certs-baseline"
OUT = "/work/kernel-mutants"
WORDS = [
    ("confirmed", "refuted", "corrected", "undetermined", "holds", "fails"),
    ("holds", "fails"), ("proof", "witness", "correction"), ("below", "above"),
    ("<", "<=", "=", ">=", ">"), ("lower", "upper"), ("primal", "dual"),
    ("C^n", "alpha >", "alpha >="),
]
RATIONAL = re.compile(r"-?[0-9]+(/[0-9]+)?\Z")

# The child: runs main() on each file alone and on the genuine list at once, prints one JSON object.
CHILD = r"""
import contextlib, io, json, sys
from subcert.certify import check as C
root, files, genuine = json.loads(sys.stdin.read())
def ask(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = C.main(argv)
    return [rc, out.getvalue(), err.getvalue()]
def unbound(f):  # every step checked (no stop at the first failure), nothing read under the root
    try:
        return list(C.verify(C.load(f), None, first_only=False))
    except Exception as exc:
        return [type(exc).__name__, str(exc)]
res = {"(all genuine)": ask(["--root", root, "--json"] + genuine)}
for f in files:
    res[f] = ask(["--root", root, "--json", f])
    res[f + " (unbound, every step)"] = unbound(f)
print(json.dumps(res))
"""


def nodes(x, path=()):
    """Every (path, value) under x, x itself included."""
    yield path, x
    if isinstance(x, dict):
        for k, v in x.items():
            yield from nodes(v, path + (k,))
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from nodes(v, path + (i,))


def get(x, path):
    for p in path:
        x = x[p]
    return x


def mutate_rational(s: str, rng) -> str:
    num, _, den = s.partition("/")
    n, d = int(num), int(den or 1)
    choice = rng.randrange(3)
    if choice == 0:
        n += rng.choice((-1, 1))
    elif choice == 1:
        n = -n if n else 1
    else:
        n, d = (d, n) if n else (1, 1)
        if d < 0:
            n, d = -n, -d
    return str(n) if d == 1 else f"{n}/{d}"


def mutate(obj, rng, step=None):
    """(description, mutant) with one change to a deep copy of obj (inside steps[step] when given), or None when
    the drawn node offers none."""
    obj = json.loads(json.dumps(obj))
    steps = obj["steps"]
    if step is not None:
        base = ("steps", step)
    else:
        base = ("steps", rng.randrange(len(steps))) if steps and rng.random() < 0.93 else ()  # stepless: the header
    where = get(obj, base)
    path, val = rng.choice(list(nodes(where, base)))
    parent = get(obj, path[:-1]) if path else None
    op = rng.randrange(6)
    if isinstance(val, bool):
        return None
    if isinstance(val, int) and op < 4:
        new = rng.choice((val + 1, val - 1, 2 * val + 1))
        parent[path[-1]] = new
        return f"{path}: int {val} -> {new}", obj
    if isinstance(val, str) and op < 4:
        for group in WORDS:
            if val in group and len(group) > 1:
                new = rng.choice([w for w in group if w != val])
                parent[path[-1]] = new
                return f"{path}: word {val!r} -> {new!r}", obj
        if RATIONAL.match(val):
            new = mutate_rational(val, rng)
            parent[path[-1]] = new
            return f"{path}: rational {val} -> {new}", obj
    if isinstance(val, list) and val:
        kind = rng.randrange(3)
        i = rng.randrange(len(val))
        if kind == 0:
            del val[i]
            return f"{path}: list entry {i} dropped", obj
        if kind == 1:
            val.insert(i, json.loads(json.dumps(val[i])))
            return f"{path}: list entry {i} duplicated", obj
        j = rng.randrange(len(val))
        if val[i] == val[j]:
            return None
        val[i], val[j] = val[j], val[i]
        return f"{path}: list entries {i} and {j} swapped", obj
    if isinstance(val, dict) and val:
        k = rng.choice(sorted(val))
        if rng.randrange(4):
            del val[k]
            return f"{path}: key {k!r} dropped", obj
        val["extra"] = "0"
        return f"{path}: key 'extra' added", obj
    return None


def ask(src: str, root: str, files: list, genuine: list) -> dict:
    env = dict(os.environ, PYTHONPATH=src)
    out = subprocess.run([sys.executable, "-c", CHILD], input=json.dumps([root, files, genuine]), env=env,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def genuine_list(certs: str) -> list:
    return sorted(glob.glob(os.path.join(certs, "reports", "*", "certificates", "*.cert.json")))


def generate(args) -> int:
    rng = random.Random(args.seed)
    genuine = genuine_list(args.certs)
    os.makedirs(args.out, exist_ok=True)
    made, log = [], {}

    def keep(out: str, obj, what: str) -> None:  # a mutant written, listed and described
        with open(out, "w", encoding="utf-8") as fh:
            json.dump(obj, fh, indent=1)
        made.append(out)
        log[out] = what
    for path in genuine:
        with open(path, encoding="utf-8") as fh:
            obj = json.load(fh)
        report = os.path.basename(os.path.dirname(os.path.dirname(path)))
        name = f"{report}.{os.path.basename(path)[: -len('.cert.json')]}"
        count, tries = 0, 0
        while count < args.per_cert and tries < 50 * args.per_cert:
            tries += 1
            got = mutate(obj, rng)
            if got is None:
                continue
            keep(os.path.join(args.out, f"{name}.m{count:02d}.cert.json"), got[1], got[0])
            count += 1
    # then every top-level step kind: per_kind mutants inside steps of that kind (rare kinds are hit too)
    by_kind: dict = {}
    for path in genuine:
        with open(path, encoding="utf-8") as fh:
            for i, st in enumerate(json.load(fh)["steps"]):
                by_kind.setdefault(str(st.get("kind")), []).append((path, i))
    for kind in sorted(by_kind):
        count, tries = 0, 0
        while count < args.per_kind and tries < 50 * args.per_kind:
            tries += 1
            path, i = rng.choice(by_kind[kind])
            with open(path, encoding="utf-8") as fh:
                got = mutate(json.load(fh), rng, i)
            if got is None:
                continue
            keep(os.path.join(args.out, f"kind-{kind}.m{count:02d}.cert.json"), got[1],
                 f"{os.path.basename(path)} {got[0]}")
            count += 1
    res = ask(args.src, args.certs, genuine + made, genuine)
    with open(os.path.join(args.out, "baseline.json"), "w", encoding="utf-8") as fh:
        json.dump({"root": args.certs, "genuine": genuine, "mutants": made, "mutations": log, "answers": res},
                  fh, indent=1, sort_keys=True)
    rcs = [v[0] for f, v in res.items() if not f.endswith("(unbound, every step)")]
    print(f"{len(genuine)} genuine, {len(made)} mutants; exit 0: {rcs.count(0)}, 1: {rcs.count(1)}, "
          f"2: {rcs.count(2)}")
    return 0


def compare(args) -> int:
    with open(os.path.join(args.out, "baseline.json"), encoding="utf-8") as fh:
        base = json.load(fh)
    res = ask(args.src, base["root"], base["genuine"] + base["mutants"], base["genuine"])
    bad = [f for f in base["answers"] if res.get(f) != base["answers"][f]]
    for f in bad:
        print(f"DIFFERS: {f} ({base['mutations'].get(f, 'genuine')})")
        print(f"  was: {base['answers'][f]}")
        print(f"  now: {res.get(f)}")
    print(f"{len(base['answers']) - len(bad)} of {len(base['answers'])} answers byte-identical")
    return 1 if bad else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate")
    g.add_argument("--certs", default=CERTS)
    g.add_argument("--out", default=OUT)
    g.add_argument("--per-cert", type=int, default=5)
    g.add_argument("--per-kind", type=int, default=8)
    g.add_argument("--seed", type=int, default=2026)
    g.add_argument("--src", default=os.path.join(ROOT, "src"), help="the package whose answers are the baseline")
    c = sub.add_parser("compare")
    c.add_argument("--out", default=OUT)
    c.add_argument("--src", default=os.path.join(ROOT, "src"))
    args = ap.parse_args()
    return generate(args) if args.cmd == "generate" else compare(args)


if __name__ == "__main__":
    sys.exit(main())
