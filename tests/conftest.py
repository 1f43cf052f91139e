"""Shared strategies and helpers: random exact masks, independent brute-force subdivision; the expensive
audits, their certificates, the checks of genuine certificates and a smoothness region computed once per test
process and shared by every test that only reads them; the xdist groups that keep their readers in one worker."""

from __future__ import annotations

import functools
import json
import os
import time
import tomllib
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from subcert.analysis import smoothness
from subcert.certify import check
from subcert.certify.assemble import audit_certificates
from subcert.certify.writer import dumps
from subcert.claims.audit import run_audit
from subcert.exact.laurent import Laurent
from subcert.exact.ratfunc import RatFunc, Ring
from subcert.scheme import load_scheme
from subcert.scheme.model import Scheme

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROOFS = os.path.join(ROOT, "proofs")
LITERATURE = os.path.join(PROOFS, "literature")
HE2025_CLAIMS = os.path.join(PROOFS, "he2025", "claims.toml")
# Tests that read the he2025 audit carry this mark: under `pytest -n` (make test) with --dist loadgroup they run
# in one worker, so the audit (the suite's most expensive computation) is made once, not once per worker.
HE2025_GROUP = pytest.mark.xdist_group("he2025-audit")
# The whole-tree `verify` runs (test_verify, test_verify_parallel: about 20 CPU-s, in subprocesses too) are the
# longest single tests and come last in collection order; xdist's loadgroup hands out groups with more tests
# first, so as one group they start early and the two workers finish together instead of one waiting for them.
VERIFY_GROUP = pytest.mark.xdist_group("verify")

# The head of a small claims file on the four-point family: a true smoothness claim (a search that can run in a
# worker) and a value claim; tests of `verify --workers` and `audit --workers` add their own claims to it.
DLG_CLAIMS_HEAD = '''
[paper]
id = "small"
title = "Searches run ahead in workers"
source = "test"

[[scheme]]
id = "dlg"
file = "dyn-levin-gregory-4point-family.toml"

[[claim]]
id = "dlg-C0-true"
location = "test"
statement = "C^0 for 1/20 <= w <= 1/10"
kind = "smoothness"
scheme = "dlg"
smoothness = 0
condition = ["1/20 <= w", "w <= 1/10"]
window = { w = "1/25:3/25" }

[[claim]]
id = "dlg-tau"
location = "test"
statement = "tau = 0 for every w"
kind = "value"
quantity = "tau"
scheme = "dlg"
expected = "0"
'''


def subprocess_env() -> dict:
    """This environment with PYTHONPATH naming the subcert under test (for the CLI in a subprocess)."""
    import subcert

    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(subcert.__file__)))
    return env


def drop_seconds(x):
    """A JSON value without its "seconds" fields (the time taken: the one field that varies between runs)."""
    if isinstance(x, dict):
        return {k: drop_seconds(v) for k, v in x.items() if k != "seconds"}
    if isinstance(x, list):
        return [drop_seconds(v) for v in x]
    return x


settings.register_profile("default", max_examples=40, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("default")


def scheme_from_mask(m: int, first: int, coeffs, name="random") -> Scheme:
    ring = Ring(())
    sym = Laurent.from_coefficients(ring, first, [RatFunc.const(ring, Fraction(c)) for c in coeffs])
    return Scheme(name, m, sym.reduced())


def poly_mul(p, q):
    """Plain convolution of coefficient lists (test-side, independent of FLINT)."""
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


@st.composite
def masks(draw, arities=(2, 3, 4, 6), min_k=0, max_k=4, normalise=True):
    """(m, first, coefficients, k): a = σ_m^k q with small random integer q, scaled so that a(1) = m."""
    m = draw(st.sampled_from(arities))
    k = draw(st.integers(min_k, max_k))
    q = draw(st.lists(st.integers(-6, 6), min_size=1, max_size=5))
    if all(c == 0 for c in q):
        q[0] = 1
    a = [Fraction(c) for c in q]
    for _ in range(k):
        a = poly_mul(a, [Fraction(1)] * m)
    total = sum(a)
    if normalise and total != 0:
        a = [c * m / total for c in a]
    first = draw(st.integers(-8, 8))
    while a and a[-1] == 0:
        a.pop()
    while a and a[0] == 0:
        a.pop(0)
        first += 1
    return m, first, a, k


def subdivide(mask_first: int, mask, m: int, p: dict[int, Fraction]) -> dict[int, Fraction]:
    """One step p_i^{new} = Σ_j a_{i − m j} p_j, straight from the refinement rule (no symbols)."""
    out: dict[int, Fraction] = {}
    for j, pj in p.items():
        if pj == 0:
            continue
        for t, a in enumerate(mask):
            if a:
                i = mask_first + t + m * j
                out[i] = out.get(i, Fraction(0)) + a * pj
    return out


def scheme_files(folder: str = LITERATURE) -> list[str]:
    """The scheme files of a folder (TOML files with an arity; claims files are not schemes)."""
    out = []
    for f in sorted(os.listdir(folder)):
        if f.endswith(".toml"):
            with open(os.path.join(folder, f), "rb") as fh:
                if "arity" in tomllib.load(fh):
                    out.append(os.path.join(folder, f))
    return out


@pytest.fixture(scope="session")
def literature_files():
    return scheme_files()


@functools.lru_cache(maxsize=None)
def shared_audit(claims_path: str):
    """``run_audit(claims_path)``, computed once per test process. The report is shared: callers only read it
    (a test that needs a fresh audit, e.g. for determinism, calls run_audit itself)."""
    return run_audit(claims_path)


@pytest.fixture(scope="session")
def he2025_audit():
    """The audit of proofs/he2025/claims.toml (about 30 s), shared read-only by every module that inspects it."""
    return shared_audit(HE2025_CLAIMS)


@functools.lru_cache(maxsize=None)
def shared_certificates(claims_path: str):
    """``audit_certificates(shared_audit(claims_path), claims_path)``: {claim id: certificate or NoCertificate},
    computed once per test process (a test that checks the producers' determinism makes its own second set).
    Callers take a copy (``copy.deepcopy``) before they change a certificate; the modules below copy once."""
    return audit_certificates(shared_audit(claims_path), claims_path)


@pytest.fixture(scope="session")
def he2025_certificates(he2025_audit):
    """The certificates of every verdict of the session's he2025 audit, made once and shared by the modules that
    check or mutate them (test_producers, test_obligations_kinds, test_smoothness_claim_certificates)."""
    return shared_certificates(HE2025_CLAIMS)


# the four-point family's C^1 crossing w* ~ 0.19273 in a window of width 1/200: both verdicts occur
DLG_C1_WINDOW = (Fraction(19, 100), Fraction(39, 200))
DLG_C1_TOL = Fraction(1, 10**4)
# one worker for the modules that read dlg_c1_region (test_smoothness, test_smoothness_certificate)
DLG_C1_GROUP = pytest.mark.xdist_group("dlg-c1-region")


@functools.lru_cache(maxsize=None)
def dlg_c1_region():
    """(region, scans): ``smoothness_region`` of the four-point family for C^1 on DLG_C1_WINDOW with tolerance
    DLG_C1_TOL and the warm start (the default), computed once per process, and the number of float scans
    (``propose_products`` calls) it made. Shared read-only by test_smoothness (the warm start against a scan at
    every centre) and test_smoothness_certificate (the certificate steps of a region across the crossing)."""
    real, calls = smoothness.propose_products, []

    def counted(*a, **k):
        calls.append(1)
        return real(*a, **k)

    dlg = load_scheme(os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml"))
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(smoothness, "propose_products", counted)
        region = smoothness.smoothness_region(dlg, 1, DLG_C1_WINDOW, tol=DLG_C1_TOL, max_seconds=60, warm=True)
    return region, len(calls)


_CHECKED: dict = {}


def checked(cert, root: str):
    """``check.verify`` of a certificate as `audit --certificates` writes it (the writer's bytes, parsed again)
    under ``root``, with the CPU seconds the check took (this process: load on the machine does not count):
    (failures, label, statement, seconds).

    The checker is deterministic and reads only the certificate and the files under ``root``, which no test
    changes (the tests that change a claims file change a copy in a temporary folder): a genuine certificate
    that several modules check with the same root (the he2025 ones: test_producers, test_obligations_kinds,
    test_smoothness_claim_certificates) is checked once per process and every one of them asserts on that
    check. A check that raises (Malformed) is not remembered. Mutated certificates are checked by their tests
    directly."""
    key = (dumps(cert), root)
    if key not in _CHECKED:
        obj = json.loads(key[0])
        t0 = time.process_time()
        failures, label, statement = check.verify(obj, root)
        _CHECKED[key] = (list(failures), label, statement, time.process_time() - t0)
    failures, label, statement, seconds = _CHECKED[key]
    return list(failures), label, statement, seconds


def pytest_configure(config):
    # registered here too, so that a run without pytest-xdist does not warn about an unknown mark
    config.addinivalue_line("markers", "xdist_group(name): run in the same xdist worker as the group's other tests")


def pytest_collection_modifyitems(config, items):
    """Under pytest-xdist's --dist loadgroup (make test), tests that share an expensive fixture run in one worker:
    the readers of the session's he2025 audit in HE2025_GROUP, and the users of a module- or class-scoped fixture
    in one group per file, so that each such fixture is made once, not once per worker. Without xdist the marks
    do nothing; a test's own xdist_group mark is kept."""
    for item in items:
        if item.get_closest_marker("xdist_group") is not None:
            continue
        if "he2025_audit" in getattr(item, "fixturenames", ()):  # also through he2025_certificates
            item.add_marker(HE2025_GROUP)
            continue
        info = getattr(item, "_fixtureinfo", None)
        defs = info.name2fixturedefs.values() if info is not None else ()
        if any(d and d[-1].scope in ("module", "class") for d in defs):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
