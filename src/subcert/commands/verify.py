"""`subcert verify`: re-prove every paper under a proofs directory, writing the reports under --out."""

from __future__ import annotations

import os

from .. import options
from ..verify import verify
from .common import naming


def run(args) -> int:
    options.path_value(args.proofs, key="proofs")
    options.path_value(args.out, key="--out")
    workers = options.int_in_range(args.workers, 1, 64, key="--workers")
    with naming("--out"):
        return verify(args.proofs, args.out, tex=args.pdf, workers=workers or os.cpu_count() or 1)
