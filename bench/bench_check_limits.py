"""Benchmark: the trusted checker's resource bounds, measured on adversarial certificates.

The bound required (docs/certificates.md, "Limits"): any certificate of at most 1 MB is answered within 60 s of
CPU on one core, at most 100 KB within 10 s, or refused with exit 2 naming the limit. Each case below is built at
the size limits for one expensive step kind (or for the JSON reader), written to a file and checked by
``python -m subcert.certify.check FILE`` in a child process; the report gives the size, the exit code, the CPU
seconds (user + sys of the child) and the first line of its output. A child still running after 1.5 times its
bound of CPU seconds is stopped (RLIMIT_CPU; reported as TIMEOUT, a violation).

    .venv/bin/python bench/bench_check_limits.py [--only NAME,...] [--list]

Cases: divides with large m, n and long coefficients; no_solution with dense polynomials of high degree;
criterion_on_interval with every sign free; holder_interval "above" with long products (exact determinants
computed here with FLINT); spectral_lower with long coefficients; polynomial_identity and class_sum whose products
explode; limit_values with a large lattice window; a 10^6-digit integer; deeply nested JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
from fractions import Fraction as F

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

from subcert.certify import check as C  # noqa: E402
from subcert.certify import kernel as K  # noqa: E402

KB = 1000


def s(x) -> str:
    return str(F(x))


def cert(*steps, verdict="holds") -> str:
    return json.dumps({"format": C.FORMAT, "subject": {"kind": "fact", "id": "bench", "statement": "",
                                                       "verdict": verdict},
                       "inputs": [], "tool": {"subcert": "", "python-flint": "", "python": ""}, "steps": list(steps)})


# ---- the cases: (name, builder) with builder() -> certificate text ------------------------------------------------

def divides(digits: int):
    """sigma_64^31 (degree 1953 <= MAX_DEGREE) times a quotient of degree 40 with ``digits``-digit coefficients."""
    def build():
        q = [F(10 ** (digits - 1) + 7 * i + 1, 7) for i in range(41)]
        a = q
        for _ in range(31):
            a = K.mul_sigma(a, 64)
        return cert({"kind": "divides", "m": 64, "n": 31, "mask": [s(c) for c in a], "quotient": [s(c) for c in q]})
    return build


def no_solution(digits: int):
    """A dense polynomial of degree 60 = MAX_ROOT_DEGREE with ``digits``-digit coefficients (Sturm on R)."""
    def build():
        dense = [[s(F(10 ** (digits - 1) + 7 * i, 1 + i % 5)), [i]] for i in range(61)]
        return cert({"kind": "no_solution", "quantity": "mask_at_one", "m": 2,
                     "family": {"vars": ["w"], "numerators": [dense + [["1", [0]]]], "denominator": [["1", [0]]]},
                     "value": {"numerator": [["2", [0]]], "denominator": [["1", [0]]]}})
    return build


def criterion(fraction: float):
    """A criterion step on the DLG family with every term free (2^free sign tests) in as many cells as
    ``fraction`` of MAX_SIGN_CHOICES allows."""
    def build():
        from subcert.certify import writer as W
        dlg = [[0, -1], [], [F(1, 2), 1], [1], [F(1, 2), 1], [], [0, -1]]
        step = W.criterion_interval_step(dlg, 2, 2, 2, F(1, 100), F(1, 10), param="w")
        signs = ["?" * len(x) for x in step["cells"][0]["signs"]]
        per = sum(len(x) - x.count("?") + 2 ** x.count("?") for x in signs)
        k = max(1, int(K.MAX_SIGN_CHOICES * fraction) // per)
        lo, hi = F(1, 100), F(1, 10)
        bps = [lo + (hi - lo) * F(i + 1, k) for i in range(k - 1)]
        ends = [lo] + bps + [hi]
        step["breakpoints"] = [s(x) for x in bps]
        step["cells"] = [{"sample": s((ends[i] + ends[i + 1]) / 2), "signs": signs} for i in range(k)]
        return cert(step)
    return build


def holder_above(N: int, ell: int):
    """holder_interval "above" on a one-parameter family with N x N transition matrices (N = MAX_N = 40) and a
    word of ``ell`` letters: G_i(h) = det(x_i q^e I - M(h)) exactly (FLINT determinants at the D + 1 integers
    the checker evaluates, Newton interpolation over Q), so every evaluation the checker makes agrees."""
    def build():
        from flint import fmpq, fmpz_mat

        m, k = 2, 1
        # d(z, p) = B(z) + p C(z) with B(1) = 1, C(1) = 0 (a(1) = m), degree N: N x N matrices
        B = [F(1 if t == 0 else (-1) ** t, 1) for t in range(N + 1)]
        B[0] += 1 - sum(B)
        Cp = [F(((t * 7) % 5) - 2) for t in range(N + 1)]
        Cp[0] -= sum(Cp)
        # a(z) = (1 + z) d(z): coefficient i is d_i + d_(i-1), a polynomial in p
        nums = []
        for i in range(N + 2):
            c0 = (B[i] if i <= N else 0) + (B[i - 1] if i >= 1 else 0)
            c1 = (Cp[i] if i <= N else 0) + (Cp[i - 1] if i >= 1 else 0)
            nums.append([s(c0), s(c1)])
        word = [t % 2 for t in range(ell)]
        e, deg = ell, 1
        D = N * e * deg
        x0, x1 = F(2), F(3)

        def det_at(h, x):
            d = [B[t] + h * Cp[t] for t in range(N + 1)]
            T = K.transition(d, m, N)
            mats = [fmpz_mat([[int(v) for v in row] for row in T[j]]) for j in range(m)]
            P = mats[word[0]]
            for letter in word[1:]:
                P = P * mats[letter]
            X = fmpz_mat(N, N, [int(x) if i == j else 0 for i in range(N) for j in range(N)])
            return fmpq(int((X - P).det()))

        G = []
        for x in (x0, x1):
            ys = [det_at(h, x) for h in range(D + 1)]
            coef = list(ys)  # Newton divided differences at 0..D, then the monomial form
            for j in range(1, D + 1):
                for i in range(D, j - 1, -1):
                    coef[i] = (coef[i] - coef[i - 1]) / j
            poly = [fmpq(0)] * (D + 1)
            for i in range(D, -1, -1):  # Horner on the Newton basis: poly = poly * (h - i) + coef[i]
                new = [fmpq(0)] * (D + 1)
                for t in range(D):
                    new[t + 1] += poly[t]
                    new[t] -= i * poly[t]
                new[0] += coef[i]
                poly = new
            while poly and poly[-1] == 0:
                poly.pop()
            G.append([str(c) for c in poly])
        step = {"kind": "holder_interval", "smoothness": 0, "centre": "0", "radius": "1/1000", "lower": "0",
                "upper": "1/1000", "verdict": "above",
                "family": {"m": m, "k": k, "param": "p", "mask_numerators": nums, "mask_denominator": ["1"]},
                "product": {"word": word, "matrix": "product", "bracket": [s(x0), s(x1)], "polynomials": G}}
        return cert(step)
    return build


def spectral_big(digits: int, reps: int, length: int):
    """spectral_lower on the canonical matrices of a mask with ``digits``-digit coefficients (a(1) = m, sigma_m^2 ||
    a), a product of ``length`` matrices: characteristic polynomial of a product of long numbers."""
    def build():
        m, kk = 2, 2
        base = [F(10 ** (digits - 1) + 3 * i + 1) for i in range(4 * reps)]
        tot = sum(base)
        a = [b / tot for b in base]
        for _ in range(kk):
            a = K.mul_sigma(a, m)
        a = [x * m / sum(a) for x in a]
        d = K.scale(K.divide_sigma(a, m, kk), F(m) ** (kk - 1))  # the checker's difference mask, unbounded
        N = max(1, -(-(len(d) - 1) // (m - 1)))
        T = [[[s(d[m * i - j + e]) if 0 <= m * i - j + e < len(d) else "0" for j in range(N)] for i in range(N)]
             for e in range(m)]
        return cert({"kind": "spectral_lower", "m": m, "k": kk, "mask": [s(x) for x in a], "size": N, "offset": 0,
                     "matrices": T, "product": [0, 1] * (length // 2), "bracket": ["1", "2"], "rho": "1/1000000"})
    return build


def identity_explosion(factors: int, terms: int):
    """polynomial_identity: one product of ``factors`` polynomials of ``terms`` terms in 8 variables (the
    expansion has up to terms^factors terms)."""
    def build():
        nv = 8
        polys = []
        for f in range(factors):
            p, t = [], 0
            while len(p) < terms:
                e = [(t // (7 ** j) + f) % 7 for j in range(nv)]
                p.append([str(1 + t % 97), e])
                t += 1
            polys.append(p)
        return cert({"kind": "polynomial_identity", "vars": [f"x{j}" for j in range(nv)], "lhs": [polys],
                     "rhs": [[[["1", [0] * nv]]]]})
    return build


def class_sum_explosion(terms: int):
    """class_sum with L = 3 on a family in 6 variables whose coefficients have ``terms`` terms: the product
    a(z) a(z^m) a(z^(m^2)) over Q[vars]."""
    def build():
        nv = 6
        P = [{tuple((t // 5 ** j + i) % 5 for j in range(nv)): F(1 + (t * 31 + i) % 89) for t in range(terms)}
             for i in range(5)]
        nums = []  # (1 + z) times the P_i: sigma_2 divides the family identically
        for i in range(6):
            c = K.mp_add(P[i] if i < 5 else {}, P[i - 1] if i else {})
            nums.append([[s(v), list(e)] for e, v in c.items()])
        fam = {"vars": [f"y{j}" for j in range(nv)], "numerators": nums, "denominator": [["1", [0] * nv]]}
        return cert({"kind": "class_sum", "family": fam, "m": 2, "n": 1, "L": 3, "terms": [["1", [["1", [0] * nv]],
                                                                                             [["1", [0] * nv]]]],
                     "residue": 0, "match": []})
    return build


def limit_window(length: int):
    """limit_values with tau of denominator 64 and a mask of ``length`` coefficients (m = 2): a lattice window
    of about 64 (length - 1) points."""
    def build():
        a = [F(0)] * length
        a[0], a[-1] = F(1), F(1)
        # a(1) = 2; tau = a'(1)/2 = (length - 1)/2 is adjusted to denominator 64 by one interior coefficient
        a[1] = F(1, 32)
        a[2] = F(-1, 32)  # keeps a(1) = 2, changes a'(1) by -1/32: tau = ((length - 1) - 1/32)/2
        tau = sum(i * c for i, c in enumerate(a)) / 2
        return cert({"kind": "limit_values", "m": 2, "tau": s(tau), "mask": [s(c) for c in a],
                     "values": [[s(F(1, 2)), "1"]]})
    return build


def big_integer(digits: int, as_string: bool):
    def build():
        x = "9" * digits
        return cert({"kind": "divides", "m": 2, "n": 1, "mask": [x if as_string else "__INT__"], "quotient": ["1"]}) \
            .replace('"__INT__"', x)
    return build


def nested(depth: int):
    def build():
        return '{"format": "%s", "x": %s%s}' % (C.FORMAT, "[" * depth, "]" * depth)
    return build


CASES = [
    ("divides m=64 n=31, 100-digit coefficients", divides(100)),
    ("divides m=64 n=31, 440-digit coefficients", divides(440)),
    ("no_solution dense degree 60, 3-digit", no_solution(3)),
    ("no_solution dense degree 60, 5-digit", no_solution(5)),
    ("no_solution dense degree 60, 900-digit", no_solution(900)),
    ("criterion every term free, MAX_SIGN_CHOICES", criterion(1.0)),
    ("holder_interval above N=40, word of 3", holder_above(40, 3)),
    ("holder_interval above N=40, word of 8", holder_above(40, 8)),
    ("holder_interval above N=24, word of 2 (near MAX_ABOVE_WORK)", holder_above(24, 2)),
    ("spectral_lower N=15, 400-digit mask", spectral_big(400, 4, 8)),
    ("spectral_lower N=15, 38-digit mask, product of 32", spectral_big(38, 4, 32)),
    ("spectral_lower N=39, 38-digit mask, product of 2", spectral_big(38, 10, 2)),
    ("spectral_lower N=15, 3-digit mask, product of 32", spectral_big(3, 4, 32)),
    ("spectral_lower N=15, 38-digit mask, product of 2", spectral_big(38, 4, 2)),
    ("spectral_lower N=19, 20-digit mask, product of 8", spectral_big(20, 5, 8)),
    ("polynomial_identity 3 factors x 1000 terms", identity_explosion(3, 1000)),
    ("polynomial_identity 24 factors x 40 terms", identity_explosion(24, 40)),
    ("class_sum L=3, 6 variables, 400-term coefficients", class_sum_explosion(400)),
    ("limit_values window 64 x 2000", limit_window(2001)),
    ("limit_values window 64 x 200", limit_window(201)),
    ("integer of 999,000 digits (JSON number)", big_integer(999_000, False)),
    ("integer of 999,000 digits (string)", big_integer(999_000, True)),
    ("JSON nested 50,000 deep", nested(50_000)),
    ("JSON nested 499,000 deep", nested(499_000)),
]


def run(text: str, bound: float) -> tuple:
    """(exit code or 'TIMEOUT', CPU seconds of the child, first output line)."""
    with tempfile.NamedTemporaryFile("w", suffix=".cert.json", delete=False) as fh:
        fh.write(text)
        path = fh.name
    cap = int(1.5 * bound) + 1

    def limit_cpu():  # the child is stopped (SIGXCPU / SIGKILL) beyond 1.5 times its bound of CPU seconds
        resource.setrlimit(resource.RLIMIT_CPU, (cap, cap + 2))

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    try:
        r = subprocess.run([sys.executable, "-m", "subcert.certify.check", path], capture_output=True, text=True,
                           preexec_fn=limit_cpu, timeout=40 * bound,
                           env={**os.environ, "PYTHONPATH": os.path.join(ROOT, "src")})
        code, out = r.returncode, (r.stdout + r.stderr).strip().splitlines()
        if code < 0:
            code, out = "TIMEOUT", [f"stopped after {cap} s of CPU (signal {-r.returncode})"]
    except subprocess.TimeoutExpired:
        code, out = "TIMEOUT", [f"stopped after {40 * bound:.0f} s of wall time"]
    finally:
        os.unlink(path)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return code, cpu, (out[0] if out else "")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", help="comma-separated substrings of case names")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    cases = [(n, b) for n, b in CASES if not args.only or any(x in n for x in args.only.split(","))]
    if args.list:
        print("\n".join(n for n, _ in cases))
        return 0
    bad = 0
    print(f"{'case':52s} {'size':>9s} {'exit':>7s} {'CPU s':>7s} {'bound':>6s}  output")
    for name, build in cases:
        text = build()
        size = len(text.encode())
        bound = 10.0 if size <= 100 * KB else 60.0
        code, cpu, line = run(text, bound)
        ok = code != "TIMEOUT" and cpu <= bound and (code in (0, 1) or code == 2 and "limit" in line)
        bad += not ok
        print(f"{name:52s} {size / KB:8.0f}K {code!s:>7s} {cpu:7.2f} {bound:6.0f}  {'ok ' if ok else 'BAD'} {line[:110]}",
              flush=True)
    print(f"{bad} case(s) beyond the bound" if bad else "every case within its bound")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
