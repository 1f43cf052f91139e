"""`subcert analyze`: the exact analysis of one scheme file, as a table or as JSON (optionally a certificate).

Imports only what the analysis and its terminal and JSON views need: no SymPy, no matplotlib.
"""

from __future__ import annotations

from .. import options
from ..analysis import analyze
from ..errors import DomainError, InputError, ResourceError
from ..scheme import load_scheme
from ..views.analysis_json import analysis_dict
from ..views.analysis_text import analysis_text
from .common import EXIT_OK, outputs, parse_at, write_cert


def run(args) -> int:
    outputs(args, "--cert")
    if args.max_L < 1:
        raise InputError("--max-L must be at least 1", file=args.file, key="--max-L")
    options.int_in_range(args.max_n, 0, None, key="--max-n", file=args.file)
    scheme = load_scheme(args.file)
    point = parse_at(args.at or [], scheme.params, args.file)
    try:
        if point:
            scheme = scheme.at(point)
        an = analyze(scheme, max_L=args.max_L, max_n=args.max_n)
    except (DomainError, ResourceError) as e:
        raise InputError(str(e), file=args.file, key="--at" if isinstance(e, DomainError) else "--max-L") from None
    if args.cert is not None:  # before the output: a closed pipe must not lose the certificate
        from ..certify.assemble import analysis_certificate  # only with --cert

        write_cert(analysis_certificate(scheme, an, args.file), args.cert, "analysis")
    if args.json:
        import json  # only for --json: the text output does not load it

        print(json.dumps(analysis_dict(an), indent=2, sort_keys=False, ensure_ascii=False))
    else:
        print(analysis_text(an))
    return EXIT_OK
