"""Reading time of long expressions: is it about linear in their length?

Medians of a few runs of RatFunc.parse on sums of n monomials and products of n linear factors (cut off at
the value limits: a product of more than 2,000 factors (1+z) is refused, and the time to refuse it is
measured). Run against two checkouts side by side:

    PYTHONPATH=/path/to/a/src python bench/bench_parse.py
    PYTHONPATH=/path/to/b/src python bench/bench_parse.py
"""

from __future__ import annotations

import statistics
import time

from subcert.errors import InputError
from subcert.exact.ratfunc import RatFunc, Ring

RING = Ring(("w",))
CASES = {
    "sum of n terms w^(i%7)*z^(i%1000)/(i%16+1)": lambda n: " + ".join(f"w^{i % 7}*z^{i % 1000}/{i % 16 + 1}"
                                                                    for i in range(n)),
    "product of n factors (1+z)": lambda n: "*".join(["(1+z)"] * n),
}


def median_seconds(text: str, runs: int) -> tuple[float, str]:
    times, outcome = [], "ok"
    for _ in range(runs):
        t = time.perf_counter()
        try:
            RatFunc.parse(RING, text)
        except InputError:
            outcome = "refused"
        times.append(time.perf_counter() - t)
    return statistics.median(times), outcome


def main() -> None:
    for name, make in CASES.items():
        print(name)
        for n in (1000, 2000, 4000, 8000):
            text = make(n)
            runs = 3 if n <= 2000 else 1
            s, outcome = median_seconds(text, runs)
            print(f"  n = {n:5d}  {len(text):7d} chars  {s:8.3f} s  ({outcome}, median of {runs})")


if __name__ == "__main__":
    main()
