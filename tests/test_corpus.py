"""Every published fact of the literature corpus, checked against the exact engine.

Each fact is its own test: it fails if the engine's answer changes. Facts on quantities whose engine is
not built yet are skipped with that reason, never passed.
"""

import os

import pytest

from subcert.facts import FactChecker
from subcert.scheme import load_scheme

from .conftest import scheme_files


def _facts():
    for path in scheme_files():
        fname = os.path.basename(path)
        for f in load_scheme(path).facts:
            yield pytest.param(path, f.key, id=f"{fname[:-5]}:{f.key}:{f.quantity}")


def _all_facts():
    for path in scheme_files():
        yield from load_scheme(path).facts


_checkers: dict = {}


@pytest.mark.parametrize("path,key", list(_facts()))
def test_published_fact(path, key):
    if path not in _checkers:
        _checkers[path] = FactChecker(load_scheme(path))
    checker = _checkers[path]
    fact = next(f for f in checker.scheme.facts if f.key == key)
    assert fact.source.strip(), "every fact cites its source"
    r = checker.check(fact)
    assert r.status == "holds", f"{r.expected!r} stated, {r.computed!r} computed: {r.detail}"


def test_corpus_covers_the_required_schemes():
    names = " ".join(load_scheme(p).name.lower() for p in scheme_files())
    for needle in ("b-spline", "chaikin", "dubuc", "6-point", "tension", "ternary"):
        assert needle in names, needle
    facts = [(f.quantity, f.value) for f in _all_facts()]
    assert ("interpolatory", "dual") in facts and ("interpolatory", "primal") in facts
    arities = {load_scheme(p).arity for p in scheme_files()}
    assert {2, 3, 4, 6} <= arities


def test_every_scheme_file_cites_a_source(literature_files):
    for path in literature_files:
        assert load_scheme(path).source, path
