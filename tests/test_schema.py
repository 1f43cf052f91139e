"""The JSON Schema of certificates (src/subcert/certify/schema.json) is a valid draft 2020-12 schema, and every
certificate the producers write validates against it (with the reference implementation, jsonschema)."""

import functools
import json
import os

import jsonschema  # a test dependency (pyproject's test extra)
import pytest

from subcert.analysis import analyze
from subcert.analysis.regularity import holder_exponent
from subcert.certify import assemble
from subcert.claims.audit import run_audit
from subcert.scheme import load_scheme

from .conftest import LITERATURE

SCHEMA = os.path.join(os.path.dirname(assemble.__file__), "schema.json")


@pytest.fixture(scope="module")
def validator():
    schema = json.load(open(SCHEMA, encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@functools.lru_cache(maxsize=None)
def _certificates():
    """The producers' certificates, made once per process; callers copy before they change one."""
    out = []
    for f in ("dubuc-deslauriers-4point.toml", "dubuc-deslauriers-6point.toml", "chaikin.toml",
              "dyn-levin-gregory-4point-family.toml"):
        s = load_scheme(os.path.join(LITERATURE, f))
        out.append(assemble.analysis_certificate(s, analyze(s), s.path))
        if not s.is_parametric:
            out.append(assemble.regularity_certificate(s, holder_exponent(s), s.path))
    claims = os.path.join(LITERATURE, "claims.toml")
    out += list(assemble.audit_certificates(run_audit(claims), claims).values())
    return [c for c in out if isinstance(c, dict)]


def test_every_produced_certificate_validates(validator):
    certs = _certificates()
    assert len(certs) >= 12
    for cert in certs:
        errors = sorted(validator.iter_errors(json.loads(json.dumps(cert))), key=lambda e: list(e.path))
        assert not errors, (cert["subject"]["id"], errors[0].message, list(errors[0].path))


def test_schema_rejects_floats_and_unknown_keys(validator):
    cert = json.loads(json.dumps(_certificates()[0]))
    bad = dict(cert, extra=1)
    assert list(validator.iter_errors(bad))
    bad = json.loads(json.dumps(cert))
    bad["steps"][0]["m"] = 2.5
    assert list(validator.iter_errors(bad))
