"""Every figure is drawn with subcert's one style (report.figures.pyplot): its bytes do not depend on which
figures the same process drew before it (verify's workers draw them in any order)."""

from __future__ import annotations

import os
import subprocess
import sys

from .conftest import ROOT, subprocess_env

# One fresh process draws the same region figure twice: first before anything set matplotlib's style, then
# after report.figures.pyplot() (what drawing a report figure leaves behind). The two must be the same bytes.
DRAW = r"""
import sys
from subcert.cli import main
from subcert.report.figures import pyplot
def draw(stem):
    main(["region", sys.argv[2], "--L", "1", "--smoothness", "0",
          "--at", "omega=3/1000", "--plot", stem])
    return [open(stem + ext, "rb").read() for ext in (".png", ".pdf")]
first = draw(sys.argv[1] + "/first")
pyplot()
print(first == draw(sys.argv[1] + "/second"))
"""


def test_a_region_figure_has_the_same_bytes_before_and_after_the_report_style_is_set(tmp_path):
    scheme = os.path.join(ROOT, "proofs", "he2025", "scheme-normalised.toml")
    out = subprocess.run([sys.executable, "-c", DRAW, str(tmp_path), scheme], capture_output=True, text=True,
                         env=subprocess_env(), check=True)
    assert out.stdout.split()[-1] == "True", out.stdout + out.stderr
