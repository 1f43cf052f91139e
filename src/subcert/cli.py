"""The `subcert` command line: the argument parser, and the dispatch to one module of commands/ per command.

Errors in the input exit with code 2 and one message; nothing is written. Building the parser imports no
command module: :func:`run_command` imports only the one asked for, so `subcert analyze` never pays for the
imports of `subcert audit` (SymPy) or of a figure (matplotlib).
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import os
import sys

from . import __version__, options
from .commands.common import EXIT_INPUT, EXIT_INTERNAL, EXIT_OK, MAX_REGION_L, MAX_STEPS
from .errors import SubcertError

COMMANDS = ("analyze", "audit", "region", "regularity", "report", "check", "verify", "smoothness")


def run_command(args) -> int:
    """Run ``args.command`` by its module subcert.commands.<command> (the one place that imports them); `region`
    with --box by subcert.commands.region2d, so that a one-parameter region does not import the 2-D engines."""
    if args.command not in COMMANDS:
        raise SubcertError(f"unknown command {args.command!r}")
    module = "region2d" if args.command == "region" and args.box else args.command
    return importlib.import_module(f"subcert.commands.{module}").run(args)


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr (``subcert: error: COMMAND: reason``) and exit 2,
    like every other input error: the usage block is for --help."""

    def error(self, message: str):
        where = self.prog.removeprefix("subcert").strip()
        self.exit(EXIT_INPUT, f"subcert: error: {where + ': ' if where else ''}{message}\n")


class _Unused:
    """Stands for the parser of a command not asked for: nothing is declared (it is never read)."""

    def add_argument(self, *args, **kwargs) -> None:
        pass


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The whole parser; with ``only`` = a command, the parser of that command alone (a run parses one command:
    building the others' parsers is most of argparse's start-up cost)."""
    p = _Parser(prog="subcert", description="Exact verification of subdivision schemes.")
    p.add_argument("--version", action="version", version=f"subcert {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    def command(name: str, **kwargs):
        return sub.add_parser(name, **kwargs) if only in (None, name) else _Unused()

    a = command("analyze", help="exact analysis of a scheme file")
    a.add_argument("file", help="scheme file (TOML)")
    a.add_argument("--at", action="append", metavar="NAME=VALUE",
                   help="fix a parameter to an exact value (repeatable), e.g. --at w=1/16")
    a.add_argument("--max-L", dest="max_L", type=int, default=3, help="largest L for the norms (default 3)")
    a.add_argument("--max-n", dest="max_n", type=int, default=None,
                   help="largest difference order for the norms (default: the sigma_m multiplicity)")
    a.add_argument("--json", action="store_true", help="print one JSON object")
    a.add_argument("--cert", metavar="FILE.cert.json", help="also write a certificate of the analysis")

    au = command("audit", help="audit a paper's claims file: one verdict per claim")
    au.add_argument("claims", help="claims file (TOML)")
    au.add_argument("--json", metavar="OUT", help="write the audit as JSON to OUT")
    au.add_argument("--quiet", action="store_true", help="no progress line per claim")
    au.add_argument("--certificates", metavar="DIR",
                    help="write one certificate per certifiable verdict into DIR, each as its verdict is reached")
    au.add_argument("--only", metavar="ID,...", action="append",
                    help="audit only these claims (comma-separated ids; repeatable)")
    au.add_argument("--pdf", metavar="FILE.pdf", help="write the referee report as PDF (needs pdflatex)")
    au.add_argument("--tex", metavar="FILE.tex",
                    help="write the referee report as LaTeX (its figures go to FILE-figures/ beside it)")
    au.add_argument("--workers", type=int, default=None, metavar="N",
                    help="processes sharing the searches (default: the number of cores); the output is the same")

    rg = command("region", help="the certified region of the norm criterion (C^n)")
    rg.add_argument("file", help="scheme file (TOML)")
    rg.add_argument("--smoothness", required=True, metavar="N[,N...]",
                    help="C^N: uses ||(1/m S_(N+1))^L|| < 1; several orders (0,1,2) in one call give one result each")
    rg.add_argument("--L", type=int, default=1, help=f"the power L, 1 to {MAX_REGION_L} (default 1)")
    rg.add_argument("--param", help="the free parameter (the others fixed with --at)")
    rg.add_argument("--at", action="append", metavar="NAME=VALUE", help="fix a parameter (repeatable)")
    rg.add_argument("--window", metavar="LO:HI", help="one-parameter window (exact ends; empty = unbounded)")
    rg.add_argument("--box", action="append", metavar="NAME=LO:HI", help="two-parameter box (one per parameter)")
    rg.add_argument("--method", choices=("boxes", "exact", "both"), default="boxes",
                    help="two parameters: interval branch-and-bound (boxes), the exact cylindrical decomposition "
                         "(exact; practical for L <= 2), or both with an agreement check")
    rg.add_argument("--workers", type=int, default=1, help="processes for the box search")
    rg.add_argument("--max-seconds", dest="max_seconds", type=float, default=60.0)
    rg.add_argument("--json", action="store_true")
    rg.add_argument("--json-boxes", dest="json_boxes", action="store_true", help="list every box in the JSON")
    rg.add_argument("--plot", metavar="FILE", help="write FILE.pdf and FILE.png")
    rg.add_argument("--cert", metavar="FILE.cert.json", help="one parameter: also write a certificate")

    rr = command("regularity", help="certified bounds on the Hoelder exponent (joint spectral radius)")
    rr.add_argument("file", help="scheme file (TOML)")
    rr.add_argument("--at", action="append", metavar="NAME=VALUE", help="fix a parameter (repeatable)")
    rr.add_argument("--max-length", dest="max_length", type=int, default=8,
                    help="exhaustive search length for products (default 8)")
    rr.add_argument("--max-seconds", dest="max_seconds", type=float, default=10.0,
                    help="time budget per scheme (CPU seconds); past it the bounds are valid but wider, partial")
    rr.add_argument("--curve", metavar="NAME=LO:HI", help="alpha along a parameter (the others fixed with --at)")
    rr.add_argument("--points", type=int, default=21, help="grid points for --curve (default 21)")
    rr.add_argument("--refine", type=int, default=0,
                    help="with --curve: zoom ROUNDS times into the best grid point's neighbours (default 0)")
    rr.add_argument("--plot", metavar="FILE", help="with --curve: write FILE.pdf and FILE.png")
    rr.add_argument("--json", action="store_true")
    rr.add_argument("--cert", metavar="FILE.cert.json", help="at a point: also write a certificate")

    rp = command("report", help="appendix tables and figures for a scheme file")
    rp.add_argument("file", help="scheme file (TOML)")
    rp.add_argument("--tables", metavar="DIR", help="write mask.tex, norms.tex, region.tex, holder.tex into DIR")
    rp.add_argument("--figures", metavar="DIR", help="write limit curves and the basic limit function into DIR")
    rp.add_argument("--at", action="append", metavar="NAME=VALUE", help="fix a parameter (repeatable)")
    rp.add_argument("--max-L", dest="max_L", type=int, default=2, help="norm table for L = 1..MAX_L (default 2)")
    rp.add_argument("--L", action="append", metavar="L,...",
                    help="the powers L of the norm and region tables, e.g. --L 1,2,4 (from 1 to 8; repeatable)")
    rp.add_argument("--steps", type=int, default=3,
                    help=f"subdivision steps for the limit curves, 1 to {MAX_STEPS} (default 3)")

    ck = command("check", help="re-check certificates with the independent checker (stdlib only)")
    ck.add_argument("certificates", nargs="+", metavar="CERT.json")
    ck.add_argument("--root", "--inputs", dest="root", metavar="DIR",
                    help="the folder the certificates' input paths are relative to (claims and scheme files)")
    ck.add_argument("--json", action="store_true", help="print one JSON object per certificate")

    v = command("verify", help="re-prove every paper under a proofs directory")
    v.add_argument("proofs", nargs="?", default="proofs")
    v.add_argument("--out", default="reports", help="where the reports are written (default reports/)")
    v.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes sharing the work (default: the number of cores); the output is the same")
    v.add_argument("--no-pdf", dest="pdf", action="store_false",
                   help="write each report's LaTeX source but do not compile it to PDF")

    sm = command("smoothness", help="the true C^N region of a one-parameter family (proved and refuted "
                                           "on whole intervals)")
    sm.add_argument("file", help="scheme file (TOML)")
    sm.add_argument("--smoothness", type=int, required=True, metavar="N", help="the smoothness C^N asked about")
    sm.add_argument("--param", metavar="P", help="the free parameter (default: the only one not fixed by --at)")
    sm.add_argument("--at", action="append", metavar="NAME=VALUE", help="fix a parameter (repeatable)")
    sm.add_argument("--window", metavar="LO:HI", required=True, help="the parameter window (exact ends)")
    sm.add_argument("--tol", metavar="EPS", help="total undecided length per crossing (default 1e-4 of the window)")
    sm.add_argument("--max-seconds", dest="max_seconds", type=float, default=120.0,
                    help="time budget (CPU seconds); past it the rest of the window is undecided, the result partial")
    sm.add_argument("--json", action="store_true")
    sm.add_argument("--cert", metavar="FILE.cert.json", help="also write a certificate (one step per interval)")
    sm.add_argument("--plot", metavar="FILE", help="write FILE.pdf and FILE.png (alpha's bounds, the bands)")
    return p


def _where(args) -> str:
    f = getattr(args, "file", None) or getattr(args, "claims", None)
    return f"{f}: " if f else ""


def main(argv: list[str] | None = None) -> int:
    """Run the command in ``argv`` and return its exit code. Without ``argv`` (the console script `subcert` and
    `python -m subcert`: the process's entry point), the command line is sys.argv[1:] and the process ends here
    with that code (:func:`_end_process`) once its output is flushed, unless something is left to run at exit."""
    code = _main(argv)
    if argv is None:
        _end_process(code)
    return code


def _end_process(code) -> None:
    """End the process now with exit status ``code``, as the interpreter's own exit would end it, when that exit
    would only free memory: the interpreter's teardown (a full garbage collection and the freeing of every
    object, most of them python-flint's tens of thousands of functions and types) costs more than many a
    command. Only when standard output and error flushed without an error (else: return, and the interpreter
    reports the failure and exits 120 as always), nothing is registered to run at exit (atexit: coverage,
    logging, multiprocessing, weakref finalizers...), no other thread is alive, no profiler or tracer is set
    and no interactive prompt follows (python -i). Every file subcert writes is closed before the command
    returns (atomic.write_text), so nothing is lost."""
    if not isinstance(code, int) or not 0 <= code <= 255:  # sys.exit's own handling of any other value
        return
    if sys.flags.inspect or sys.getprofile() is not None or sys.gettrace() is not None:
        return
    if getattr(atexit, "_ncallbacks", lambda: 1)() != 0:
        return
    threading = sys.modules.get("threading")
    if threading is not None and threading.active_count() != 1:
        return
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except Exception:  # a closed pipe, a full disk: the interpreter's exit reports it as it always has
        return
    os._exit(code)


def _main(argv: list[str] | None) -> int:
    argv = options.join_dash_values(sys.argv[1:] if argv is None else argv)
    first = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(first if first in COMMANDS else None)
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or a usage error already printed on one line
        return e.code if isinstance(e.code, int) else EXIT_INPUT
    try:
        return run_command(args)
    except SubcertError as e:
        print(f"subcert: error: {e}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("subcert: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (e.g. `| head`): not an error of subcert's
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return EXIT_OK
    except RecursionError:
        print(f"subcert: error: {_where(args)}input nested too deeply", file=sys.stderr)
        return EXIT_INPUT
    except ValueError as e:
        if "integer string conversion" not in str(e):  # Python's int/str limit; any other is a bug
            return _internal(e)
        print(f"subcert: error: {_where(args)}a number of the result has more than {sys.get_int_max_str_digits()} "
              "digits, more than Python prints; use smaller --max-L / --L or smaller coefficients", file=sys.stderr)
        return EXIT_INPUT
    except OverflowError:  # floats propose and draw: an exact value past 1.8e308 cannot be shown as one
        print(f"subcert: error: {_where(args)}a value of the scheme is beyond the floating-point range "
              "(about 1.8e308) of the numeric proposals and views; rescale the mask", file=sys.stderr)
        return EXIT_INPUT
    except Exception as e:  # an internal error is a bug: say so plainly, no traceback unless asked
        return _internal(e)


def _internal(e: Exception) -> int:
    if os.environ.get("SUBCERT_DEBUG"):
        raise e
    print(f"subcert: internal error: {type(e).__name__}: {e} (set SUBCERT_DEBUG=1 for a traceback; "
          "please report)", file=sys.stderr)
    return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
