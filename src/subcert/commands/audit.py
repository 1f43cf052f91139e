"""`subcert audit`: one verdict per claim of a claims file; the report, certificates and JSON on request."""

from __future__ import annotations

import os
import sys

from .. import options
from ..review import audit_command
from .common import EXIT_FAIL, EXIT_OK, outputs


def run(args) -> int:
    outputs(args, "--json", "--certificates", "--pdf", "--tex")
    workers = options.int_in_range(args.workers, 1, 64, key="--workers")
    report, status = audit_command(args.claims, json_out=args.json, pdf=args.pdf, tex=args.tex, only=args.only,
                                   certificates=args.certificates, quiet=args.quiet,
                                   workers=workers or os.cpu_count() or 1)
    print(report.to_text())
    if status is not None:
        ok, msg = status
        print(f"subcert: {msg}" if ok else f"subcert: the report did not compile: {msg}", file=sys.stderr)
        if not ok:
            return EXIT_FAIL
    return EXIT_OK
