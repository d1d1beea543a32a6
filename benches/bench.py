#!/usr/bin/env python3
"""The SPEC 12 performance figures of fingertrack, measured from Python in one run.

Not a test: it measures whatever the installed ``fingertrack`` is, as ratios to baselines
measured in the same run (the development machine is shared and noisy), and writes
``benches/RESULTS.md`` (figures, the goals beside them, met or not, the machine, its load
average before and after, the date and the git commit) besides printing a table.

    python benches/bench.py                       # the full run (a few minutes)
    python benches/bench.py --quick --out /tmp/r.md   # small sizes, seconds
    python benches/bench.py --max-n 1000000       # growth only up to 10^6

Figures (SPEC 12):

1. ``ft.analyze`` of a random convex 10^6-gon (built once with ``ft.random_convex_polygon``)
   against one numpy read pass over its coordinates (``coords.sum()``), with the
   ``ft.Polygon`` construction excluded and included; goal at most 20x.
2. The growth exponent of ``ft.analyze`` from 10^3 to 10^7 (least-squares slope of log time
   against log n) on the generator, ``ft.arc_over_long_edge`` and ``ft.pizza_slice``; goal
   0.95 to 1.10.
3. ``binary_search`` against the fastest method of ``ft.pairing_table`` (numpy columns, no
   networkx: the measurement is of the algorithm); goal within 3x.
4. ``all_pairs`` at n = 10^4 against a pure-Python all-pairs reference of SPEC 5's strict
   rule (floats, plain loops), timed on a subset of the edges and extrapolated to all
   pairs; goal at least 100x faster.
5. Batch throughput: ``ft.analyze_batch`` of random convex octagons with ``workers=1``
   (goal 10^6 polygons/s) and the speedup of ``workers=2`` (goal 1.7x).
6. Per-call overhead of ``ft.analyze(square)`` above the raw binding
   ``fingertrack._fingertrack.analyze`` (goal at most 1 microsecond).

Every time is the minimum (and the median) of several repeats, each repeat calibrated to
last long enough for the clock; the spread ``median / min - 1`` is reported as the noise.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
import timeit
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import fingertrack as ft
from fingertrack import _fingertrack

ROOT = Path(__file__).resolve().parent.parent
SEED = 12


# ------------------------------------------------------------------------------- timing
@dataclass
class Timing:
    """Seconds per call: the minimum and median of the repeats."""

    best: float
    median: float
    repeats: int
    number: int

    @property
    def noise(self) -> float:
        return self.median / self.best - 1.0 if self.best > 0 else float("nan")


def measure(
    fn: Callable[[], Any], *, min_time: float, repeats: int, max_total: float = 20.0
) -> Timing:
    """Time `fn`: calls per repeat calibrated so that a repeat lasts at least `min_time`;
    `repeats` repeats (fewer when one call is long, so that about `max_total` seconds is the
    most spent)."""
    return measure_group({"fn": fn}, min_time=min_time, repeats=repeats, max_total=max_total)["fn"]


def measure_group(
    fns: dict[Any, Callable[[], Any]],
    *,
    min_time: float,
    repeats: int,
    max_total: float = 20.0,
) -> dict[Any, Timing]:
    """Time several functions round-robin (repeat k of each runs next to repeat k of the
    others), so that a burst of load on the shared machine hits all of them alike and their
    ratios stay meaningful. Calibration as :func:`measure`."""
    numbers: dict[Any, int] = {}
    per_round = 0.0
    for name, fn in fns.items():
        t0 = time.perf_counter()
        fn()  # warm-up (first-call effects are reported separately where they matter)
        once = max(time.perf_counter() - t0, 1e-9)
        numbers[name] = max(1, math.ceil(min_time / once))
        per_round += once * numbers[name]
    if per_round * repeats > max_total:
        repeats = max(3, int(max_total / per_round))
    else:  # cheap: more repeats (up to 3x, within a second or so), more chances of a quiet one
        repeats = max(repeats, min(3 * repeats, int(1.0 / per_round)))
    samples: dict[Any, list[float]] = {name: [] for name in fns}
    for _ in range(repeats):
        for name, fn in fns.items():
            number = numbers[name]
            t = time.perf_counter()
            for _ in range(number):
                fn()
            samples[name].append((time.perf_counter() - t) / number)
    return {
        name: Timing(min(v), statistics.median(v), repeats, numbers[name])
        for name, v in samples.items()
    }


def fmt_time(s: float) -> str:
    if not math.isfinite(s):
        return "n/a"
    if s >= 1:
        return f"{s:.3f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3f} ms"
    if s >= 1e-6:
        return f"{s * 1e6:.3f} µs"
    return f"{s * 1e9:.1f} ns"


def fmt_n(n: int) -> str:
    e = round(math.log10(n)) if n > 0 else 0
    return f"10^{e}" if 10**e == n else f"{n:,}"


# ------------------------------------------------------------------------------- results
@dataclass
class Goal:
    """One SPEC 12 figure: what was measured, the goal and whether it is met."""

    name: str
    measured: str
    goal: str
    met: bool | None  # None: not measured
    note: str = ""


@dataclass
class Report:
    goals: list[Goal] = field(default_factory=list)
    sections: list[tuple[str, list[str]]] = field(default_factory=list)

    def section(self, title: str, lines: list[str]) -> None:
        self.sections.append((title, lines))
        print(f"\n## {title}")
        for line in lines:
            print(line)


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def met_text(met: bool | None) -> str:
    return {True: "met", False: "not met", None: "not measured"}[met]


# ------------------------------------------------------------------------------- machine
def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def load_average() -> str:
    try:
        a, b, c = os.getloadavg()
        return f"{a:.2f} {b:.2f} {c:.2f}"
    except OSError:
        return "n/a"


def git_commit() -> str:
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short=12", "HEAD"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        return head + (" (work tree modified)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "n/a"


def cores() -> str:
    logical = os.cpu_count() or 0
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = logical
    return f"{usable} usable ({logical} logical)"


# ------------------------------------------------------------------------------- figures
FAMILIES: dict[str, Callable[[int], ft.Polygon]] = {
    "random": lambda n: ft.random_convex_polygon(n, seed=SEED),
    "arc_over_long_edge": ft.arc_over_long_edge,
    "pizza_slice": ft.pizza_slice,
}


def sizes(lo: int, hi: int) -> list[int]:
    out, n = [], lo
    while n <= hi:
        out.append(n)
        n *= 10
    return out


def figure_read_pass(rep: Report, n: int, cfg: Config) -> None:
    """1. analyze of a random convex n-gon against one numpy read pass."""
    P = ft.random_convex_polygon(n, seed=SEED)
    coords = np.ascontiguousarray(P.vertices, dtype=np.float64)
    t = time.perf_counter()
    first = ft.analyze(P)
    cold = time.perf_counter() - t
    tm = measure_group(
        {
            "read": coords.sum,
            "excl": lambda: ft.analyze(P),
            "incl": lambda: ft.analyze(ft.Polygon(coords)),
            "build": lambda: ft.Polygon(coords),
        },
        min_time=cfg.min_time,
        repeats=cfg.repeats,
        max_total=60.0,
    )
    read, excl, incl, build = tm["read"], tm["excl"], tm["incl"], tm["build"]
    r_excl, r_incl = excl.best / read.best, incl.best / read.best
    rows = [
        [
            "numpy read pass `coords.sum()`",
            fmt_time(read.best),
            fmt_time(read.median),
            f"{read.noise:.0%}",
            "1",
        ],
        [
            "`ft.Polygon(coords)`",
            fmt_time(build.best),
            fmt_time(build.median),
            f"{build.noise:.0%}",
            f"{build.best / read.best:.1f}",
        ],
        [
            "`ft.analyze(P)` (P built once)",
            fmt_time(excl.best),
            fmt_time(excl.median),
            f"{excl.noise:.0%}",
            f"{r_excl:.1f}",
        ],
        ["`ft.analyze(P)`, first call", fmt_time(cold), "", "", f"{cold / read.best:.1f}"],
        [
            "`ft.analyze(ft.Polygon(coords))`",
            fmt_time(incl.best),
            fmt_time(incl.median),
            f"{incl.noise:.0%}",
            f"{r_incl:.1f}",
        ],
    ]
    lines = [
        f"Random convex {fmt_n(n)}-gon (`ft.random_convex_polygon({n}, seed={SEED})`), verdict "
        f"`{first.verdict}` ({first.reason}).",
        "",
        *table(["what", "min", "median", "noise", "x read pass"], rows),
    ]
    rep.section(f"1. analyze vs one read pass (n = {fmt_n(n)})", lines)
    rep.goals.append(
        Goal(
            f"analyze / read pass, {fmt_n(n)}-gon, Polygon built once",
            f"{r_excl:.1f}x",
            "<= 20x",
            r_excl <= 20,
        )
    )
    rep.goals.append(
        Goal(
            f"analyze / read pass, {fmt_n(n)}-gon, ft.Polygon included",
            f"{r_incl:.1f}x",
            "<= 20x",
            r_incl <= 20,
        )
    )


def growth_times(ns: list[int], cfg: Config) -> dict[str, list[tuple[int, Timing, Timing]]]:
    """`ft.analyze(P)` and the read pass on each family at each n (in this process)."""
    out: dict[str, list[tuple[int, Timing, Timing]]] = {}
    for name, make in FAMILIES.items():
        out[name] = []
        for n in ns:
            P = make(n)
            coords = np.ascontiguousarray(P.vertices)
            both = measure_group(
                {"analyze": lambda P=P: ft.analyze(P), "read": coords.sum},
                min_time=cfg.min_time,
                repeats=cfg.repeats,
            )
            out[name].append((n, both["analyze"], both["read"]))
            del P, coords
    return out


def one_thread_growth(ns: list[int], cfg: Config) -> dict[str, list[tuple[int, float]]]:
    """The best `ft.analyze(P)` times of [`growth_times`] in a child process whose thread pool
    has one thread (`RAYON_NUM_THREADS=1`): the algorithm's growth, without the second core
    that only polygons of more than 1024 edges use."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--growth-json", "--max-n", str(ns[-1])]
    if cfg.quick:
        cmd.append("--quick")
    env = {**os.environ, "RAYON_NUM_THREADS": "1"}
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    data = json.loads(done.stdout.strip().splitlines()[-1])
    return {k: [(int(n), float(t)) for n, t in v] for k, v in data.items()}


def slope_of(ns: list[int], ts: list[float]) -> float:
    """Least-squares slope of log t against log n (NaN for fewer than two sizes)."""
    if len(ns) < 2:
        return float("nan")
    return float(np.polyfit(np.log(ns), np.log(ts), 1)[0])


def figure_growth(rep: Report, ns: list[int], cfg: Config) -> None:
    """2. The growth exponent of analyze on the three families: on one thread (the goal:
    the algorithm's growth) and with every core (as users call it)."""
    rows: list[list[str]] = []
    wall = growth_times(ns, cfg)
    single = one_thread_growth(ns, cfg)
    slopes: dict[str, tuple[float, float]] = {}
    for name, runs in wall.items():
        one = dict(single[name])
        prev: tuple[int, float] | None = None
        for n, tm, read in runs:
            local = f"{math.log10(one[n] / prev[1]) / math.log10(n / prev[0]):.2f}" if prev else ""
            prev = (n, one[n])
            rows.append(
                [
                    name,
                    fmt_n(n),
                    fmt_time(one[n]),
                    fmt_time(one[n] / n),
                    local,
                    fmt_time(tm.best),
                    fmt_time(tm.median),
                    f"{tm.noise:.0%}",
                    f"{tm.best / read.best:.0f}",
                ]
            )
        slopes[name] = (
            slope_of(ns, [one[n] for n in ns]),
            slope_of(ns, [tm.best for _, tm, _ in runs]),
        )
    lines = [
        f"`ft.analyze(P)` on prebuilt polygons, n = {', '.join(fmt_n(n) for n in ns)}; slope of "
        "log(min time) against log n by least squares. The goal is read on one thread (a child "
        "process with `RAYON_NUM_THREADS=1`): polygons of more than 1024 edges are split over "
        "both cores, smaller ones cannot be, so with every core the large sizes run up to 2x "
        "faster than the algorithm's growth alone would give (the last columns, this process).",
        "",
        *table(
            [
                "family",
                "n",
                "1 thread min",
                "per vertex",
                "exponent from the previous n",
                "all cores min",
                "median",
                "noise",
                "x read pass",
            ],
            rows,
        ),
        "",
        *table(
            ["family", "growth exponent, 1 thread", "all cores"],
            [[k, f"{a:.3f}", f"{b:.3f}"] for k, (a, b) in slopes.items()],
        ),
    ]
    rep.section(f"2. growth of analyze ({fmt_n(ns[0])} to {fmt_n(ns[-1])})", lines)
    for name, (s, s_all) in slopes.items():
        ok = None if math.isnan(s) else 0.95 <= s <= 1.10
        rep.goals.append(
            Goal(
                f"growth exponent of analyze, {name}, {fmt_n(ns[0])}..{fmt_n(ns[-1])}, 1 thread",
                f"{s:.3f}",
                "0.95 to 1.10",
                ok,
                f"all cores {s_all:.3f}",
            )
        )


def figure_methods(rep: Report, ns: list[int], all_pairs_max: int, cfg: Config) -> None:
    """3. binary_search against the fastest pairing method."""
    rows: list[list[str]] = []
    worst = 0.0
    for name, make in FAMILIES.items():
        for n in ns:
            P = make(n)
            methods = [
                m
                for m in ("auto", "binary_search", "all_pairs")
                if m != "all_pairs" or n <= all_pairs_max
            ]
            times = measure_group(
                {m: (lambda P=P, m=m: ft.pairing_table(P, method=m)) for m in methods},
                min_time=cfg.min_time,
                repeats=cfg.repeats,
            )
            fastest = min(times, key=lambda m: times[m].best)
            ratio = times["binary_search"].best / times[fastest].best
            worst = max(worst, ratio)
            rows.append(
                [name, fmt_n(n)]
                + [
                    fmt_time(times[m].best) if m in times else "-"
                    for m in ("auto", "binary_search", "all_pairs")
                ]
                + [fastest, f"{ratio:.2f}"]
            )
    lines = [
        "`ft.pairing_table(P, method=...)` (strict rule, numpy columns); min of repeats. "
        f"`all_pairs` up to n = {fmt_n(all_pairs_max)}.",
        "",
        *table(
            [
                "family",
                "n",
                "auto",
                "binary_search",
                "all_pairs",
                "fastest",
                "binary_search / fastest",
            ],
            rows,
        ),
    ]
    rep.section("3. binary_search vs the fastest method", lines)
    rep.goals.append(
        Goal(
            "binary_search / fastest method (worst case over families and n)",
            f"{worst:.2f}x",
            "<= 3x",
            worst <= 3,
        )
    )


def reference_edges(v: np.ndarray) -> list[tuple[float, ...]]:
    """Per edge: start and end points, direction vector, unit direction (floats)."""
    n = len(v)
    out = []
    for i in range(n):
        x0, y0 = float(v[i][0]), float(v[i][1])
        x1, y1 = float(v[(i + 1) % n][0]), float(v[(i + 1) % n][1])
        dx, dy = x1 - x0, y1 - y0
        length = math.hypot(dx, dy)
        out.append((x0, y0, x1, y1, dx, dy, dx / length, dy / length))
    return out


def reference_strict(e: list[tuple[float, ...]], i: int, j: int) -> bool:
    """SPEC 5's strict rule for edges i, j in floats, written out plainly."""
    xi, yi, xi1, yi1, di_x, di_y, ti_x, ti_y = e[i]
    xj, yj, xj1, yj1, dj_x, dj_y, tj_x, tj_y = e[j]
    cr = di_x * dj_y - di_y * dj_x  # of the raw directions: exact for integer input
    if cr == 0.0:
        return False  # parallel: never strict
    # apex V = line_i ∩ line_j
    s = ((xj - xi) * dj_y - (yj - yi) * dj_x) / cr
    vx, vy = xi + s * di_x, yi + s * di_y
    # rays of the wedge: along each line, the direction on the inner (left) side of the other
    ui_x, ui_y = (ti_x, ti_y) if cr < 0 else (-ti_x, -ti_y)
    uj_x, uj_y = (tj_x, tj_y) if cr > 0 else (-tj_x, -tj_y)
    cos_t = ui_x * uj_x + ui_y * uj_y
    if cos_t <= 0.0:
        return False  # theta >= pi/2
    # apex distances of each edge's ends along its ray
    p = (xi - vx) * ui_x + (yi - vy) * ui_y
    q = (xi1 - vx) * ui_x + (yi1 - vy) * ui_y
    a_i, b_i = (p, q) if p <= q else (q, p)
    p = (xj - vx) * uj_x + (yj - vy) * uj_y
    q = (xj1 - vx) * uj_x + (yj1 - vy) * uj_y
    a_j, b_j = (p, q) if p <= q else (q, p)
    if a_i < 0.0 or a_j < 0.0:
        return False  # an edge not on its closed ray
    return max(a_i, a_j) <= min(b_i, b_j) * cos_t


def reference_all_pairs(
    v: np.ndarray, rows: range | list[int] | None = None
) -> list[tuple[int, int]]:
    """All pairs i < j (of the given rows i) tested one by one: the pure-Python reference."""
    e = reference_edges(v)
    n = len(e)
    out = []
    for i in rows if rows is not None else range(n):
        for j in range(i + 1, n):
            if reference_strict(e, i, j):
                out.append((i, j))
    return out


def figure_all_pairs(rep: Report, n: int, check_n: int, budget: float, cfg: Config) -> None:
    """4. all_pairs against the pure-Python reference."""
    # correctness of the reference first, in full, on smaller polygons of each family
    checks = [ft.random_convex_polygon(check_n, seed=s) for s in range(3)]
    checks += [ft.arc_over_long_edge(check_n // 2), ft.pizza_slice(check_n // 2)]
    ref_count = 0
    agree = True
    for Q in checks:
        ref_pairs = reference_all_pairs(Q.vertices)
        agree &= ref_pairs == ft.pairing_table(Q, method="all_pairs").pairs()
        ref_count += len(ref_pairs)
    P = ft.random_convex_polygon(n, seed=SEED)
    core = measure(
        lambda: ft.pairing_table(P, method="all_pairs"), min_time=cfg.min_time, repeats=cfg.repeats
    )
    total_pairs = n * (n - 1) // 2
    # the reference on rows spread over the polygon, as many as fit in the budget
    e = reference_edges(P.vertices)
    t0 = time.perf_counter()
    tested = 0
    rows_done = 0
    order = [int(k) for k in np.linspace(0, n - 2, num=min(n - 1, 4000)).round()]
    for i in order:
        for j in range(i + 1, n):
            reference_strict(e, i, j)
        tested += n - 1 - i
        rows_done += 1
        if time.perf_counter() - t0 > budget:
            break
    elapsed = time.perf_counter() - t0
    full = tested == total_pairs
    ref_time = elapsed / tested * total_pairs
    speedup = ref_time / core.best
    how = (
        "the whole reference timed"
        if full
        else f"the reference timed on {rows_done} rows ({tested:,} of {total_pairs:,} pairs, "
        f"{elapsed:.1f} s) and extrapolated linearly in the number of pairs"
    )
    lines = [
        f"Random convex {fmt_n(n)}-gon; {how}. The reference (`reference_strict` in this script) "
        "is SPEC 5's strict rule in floats with plain loops; on three random convex "
        f"{check_n}-gons, an arc over a long edge and a pizza slice of {check_n // 2} it lists "
        f"{ref_count} strict pairs in all, {'the same as' if agree else 'NOT the same as'} "
        '`ft.pairing_table(method="all_pairs")`.',
        "",
        *table(
            ["what", "time", "per pair"],
            [
                [
                    '`ft.pairing_table(P, method="all_pairs")` (min)',
                    fmt_time(core.best),
                    fmt_time(core.best / total_pairs),
                ],
                [
                    "pure-Python reference (all pairs)" + ("" if full else ", extrapolated"),
                    fmt_time(ref_time),
                    fmt_time(ref_time / total_pairs),
                ],
                ["speedup", f"{speedup:,.0f}x", ""],
            ],
        ),
    ]
    rep.section(f"4. all_pairs vs a pure-Python reference (n = {fmt_n(n)})", lines)
    rep.goals.append(
        Goal(
            f"all_pairs speedup over pure Python, {fmt_n(n)}-gon",
            f"{speedup:,.0f}x",
            ">= 100x",
            speedup >= 100,
            "" if full else "reference extrapolated",
        )
    )
    rep.goals.append(
        Goal(
            f"pure-Python reference agrees with all_pairs ({len(checks)} polygons)",
            "yes" if agree else "no",
            "yes",
            agree,
        )
    )


def octagons(count: int, unique: int) -> tuple[np.ndarray, np.ndarray]:
    """`count` random convex octagons (flat coords, offsets): `unique` distinct ones
    (seeds 0..unique-1), repeated."""
    base = np.concatenate([ft.random_convex_polygon(8, seed=s).vertices for s in range(unique)])
    reps = -(-count // unique)
    coords = np.ascontiguousarray(np.tile(base, (reps, 1))[: 8 * count])
    offsets = np.arange(0, 8 * count + 1, 8, dtype=np.int64)
    return coords, offsets


def figure_batch(rep: Report, counts: list[int], unique: int, cfg: Config) -> None:
    """5. Batch throughput on random octagons, one and two workers."""
    rows: list[list[str]] = []
    best_rate, best_speedup = 0.0, 0.0
    top = counts[-1]
    for m in counts:
        coords, offsets = octagons(m, unique)
        tm = measure_group(
            {
                w: (lambda c=coords, o=offsets, w=w: ft.analyze_batch(c, o, workers=w))
                for w in (1, 2)
            },
            min_time=cfg.min_time,
            repeats=cfg.repeats,
            max_total=60.0,
        )
        one, two = tm[1], tm[2]
        rate1, rate2 = m / one.best, m / two.best
        speedup = one.best / two.best
        if m == top:
            best_rate, best_speedup = rate1, speedup
        rows.append(
            [
                fmt_n(m),
                fmt_time(one.best),
                fmt_time(one.median),
                f"{rate1:,.0f}",
                fmt_time(two.best),
                f"{rate2:,.0f}",
                f"{speedup:.2f}",
            ]
        )
    b = ft.analyze_batch(*octagons(min(unique, top), unique), workers=1)
    share = np.bincount(b.verdict, minlength=3)[:3] / len(b)
    lines = [
        "`ft.analyze_batch(coords, offsets, workers=w)` over random convex octagons "
        f"({unique:,} distinct "
        f"ones, `ft.random_convex_polygon(8, seed=s)`, repeated); verdicts of the distinct ones: "
        f"{share[1]:.1%} rotatable, {share[0]:.1%} not rotatable, {share[2]:.1%} unknown.",
        "",
        *table(
            [
                "polygons",
                "1 worker min",
                "median",
                "polygons/s",
                "2 workers min",
                "polygons/s",
                "speedup",
            ],
            rows,
        ),
    ]
    rep.section("5. batch throughput (random octagons)", lines)
    rep.goals.append(
        Goal(
            f"analyze_batch, one worker, {fmt_n(top)} octagons",
            f"{best_rate:,.0f} /s",
            ">= 1,000,000 /s",
            best_rate >= 1e6,
        )
    )
    rep.goals.append(
        Goal(
            f"analyze_batch, two workers / one, {fmt_n(top)} octagons",
            f"{best_speedup:.2f}x",
            ">= 1.7x",
            best_speedup >= 1.7,
            "needs two idle cores",
        )
    )


def raw_analyze(core: Any) -> Any:
    try:
        return _fingertrack.analyze(core, 9, None)
    except TypeError:  # a changed binding signature: the defaults
        return _fingertrack.analyze(core)


def paired_difference(
    a: str, b: str, g: dict[str, Any], *, number: int, pairs: int
) -> tuple[float, float]:
    """Median and lower quartile of ``time(a) - time(b)`` per call over `pairs` adjacent
    pairs of `number` calls each: a slow spell of the shared machine that lasts longer than a
    pair slows both sides alike, so the paired difference stays put where the minima of
    separately timed calls do not."""
    ta, tb = timeit.Timer(a, globals=g), timeit.Timer(b, globals=g)
    diffs = []
    for k in range(pairs):
        if k % 2:  # alternate which goes first
            da = ta.timeit(number)
            db = tb.timeit(number)
        else:
            db = tb.timeit(number)
            da = ta.timeit(number)
        diffs.append((da - db) / number)
    diffs.sort()
    return statistics.median(diffs), diffs[len(diffs) // 4]


def figure_overhead(rep: Report, cfg: Config) -> None:
    """6. Per-call overhead of ft.analyze(square) above the raw binding."""
    sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    sq_list = sq.tolist()
    P = ft.Polygon(sq)
    core = P._core
    raw_analyze(core)
    g = {
        "ft": ft,
        "P": P,
        "core": core,
        "raw": raw_analyze,
        "m": _fingertrack,
        "sq": sq,
        "sq_list": sq_list,
    }
    cases = [
        ("`_fingertrack.analyze(core, 9, None)` (raw binding)", "m.analyze(core, 9, None)"),
        ("`ft.analyze(P)`", "ft.analyze(P)"),
        ("`_fingertrack.Polygon(sq, False)` (raw)", "m.Polygon(sq, False)"),
        ("`ft.Polygon(sq)`", "ft.Polygon(sq)"),
        ("`ft.analyze(sq)` (array, Polygon built inside)", "ft.analyze(sq)"),
        ("`ft.analyze(sq_list)` (nested list)", "ft.analyze(sq_list)"),
    ]
    try:
        _fingertrack.analyze(core, 9, None)
    except TypeError:
        cases[0] = ("`_fingertrack.analyze(core)` (raw binding)", "m.analyze(core)")
    number = cfg.timeit_number
    # round-robin: repeat k of every call runs next to repeat k of the others
    timers = {label: timeit.Timer(stmt, globals=g) for label, stmt in cases}
    samples: dict[str, list[float]] = {label: [] for label, _ in cases}
    for _ in range(cfg.timeit_repeat):
        for label, timer in timers.items():
            try:
                samples[label].append(timer.timeit(number) / number)
            except TypeError:
                samples[label].append(float("nan"))
    res = {label: (min(v), statistics.median(v)) for label, v in samples.items()}
    labels = [label for label, _ in cases]
    raw, wrapped, raw_poly, poly, incl, incl_list = (res[label][0] for label in labels)
    # the work itself, without any per-call cost: a batch of squares, per ring
    squares = 10_000 if cfg.quick else 100_000
    sq_coords = np.ascontiguousarray(np.tile(sq, (squares, 1)))
    sq_offsets = np.arange(0, 4 * squares + 1, 4, dtype=np.int64)
    work = (
        measure(
            lambda: ft.analyze_batch(sq_coords, sq_offsets, workers=1),
            min_time=cfg.min_time,
            repeats=cfg.repeats,
        ).best
        / squares
    )
    over_work = incl - work
    raw_stmt = cases[0][1]
    # the raw binding doing the work of ft.analyze(sq): analyze of the coordinates themselves
    # where the binding takes them (since session 3), else raw Polygon + raw analyze
    raw_both = f"m.analyze(sq{raw_stmt[len('m.analyze(core') :]}"
    try:
        eval(raw_both, g)
    except TypeError:
        raw_both = f"m.analyze(m.Polygon(sq, False){raw_stmt[len('m.analyze(core') :]}"
    pairs = 100 if cfg.quick else 1000
    over, over_q = paired_difference("ft.analyze(P)", raw_stmt, g, number=50, pairs=pairs)
    over_incl, over_incl_q = paired_difference(
        "ft.analyze(sq)", raw_both, g, number=50, pairs=pairs
    )
    bases = [
        "",
        "raw analyze",
        "",
        "raw Polygon",
        "raw Polygon + raw analyze",
        "raw Polygon + raw analyze",
    ]
    above = [  # differences of minima (the summary uses the paired medians below)
        float("nan"),
        wrapped - raw,
        float("nan"),
        poly - raw_poly,
        incl - raw - raw_poly,
        incl_list - raw - raw_poly,
    ]
    rows = [
        [label, fmt_time(res[label][0]), fmt_time(res[label][1]), base, fmt_time(x) if base else ""]
        for label, base, x in zip(labels, bases, above, strict=True)
    ]
    lines = [
        f"timeit, {cfg.timeit_repeat} repeats of {number:,} calls (round-robin over the calls), "
        "min and median per call. "
        "Overhead = min time minus the min time of the raw binding calls doing the same work.",
        "",
        *table(["call", "min", "median", "compared with", "overhead"], rows),
        "",
        f"Paired differences ({pairs} adjacent pairs of 50 calls each, alternating; median, "
        "lower quartile in brackets): `ft.analyze(P)` above the raw analyze "
        f"{fmt_time(over)} ({fmt_time(over_q)}); `ft.analyze(sq)` above `{raw_both}` "
        f"{fmt_time(over_incl)} ({fmt_time(over_incl_q)}). The summary uses these medians.",
        "",
        f"The work itself, without per-call costs: `ft.analyze_batch` of {squares:,} squares "
        f"(validation and verdict, one worker) takes {fmt_time(work)} per square, so a call "
        f"`ft.analyze(sq)` costs {fmt_time(over_work)} above the work (the raw binding's own "
        f"cost, {fmt_time(raw + raw_poly - work)}, included).",
    ]
    rep.section("6. per-call overhead (unit square)", lines)
    rep.goals.append(
        Goal(
            "ft.analyze(sq) above the work (analyze_batch per square)",
            fmt_time(over_work),
            "<= 1 µs",
            over_work <= 1e-6,
            "SPEC's wording",
        )
    )
    rep.goals.append(
        Goal(
            "ft.analyze(P) above the raw binding (square)", fmt_time(over), "<= 1 µs", over <= 1e-6
        )
    )
    rep.goals.append(
        Goal(
            f"ft.analyze(coords) above `{raw_both}` (square)",
            fmt_time(over_incl),
            "<= 1 µs",
            over_incl <= 1e-6,
        )
    )


# ------------------------------------------------------------------------------- main
@dataclass
class Config:
    quick: bool
    max_n: int
    min_time: float
    repeats: int
    timeit_number: int
    timeit_repeat: int


def render(
    rep: Report, cfg: Config, machine: dict[str, str], argv: list[str], seconds: float
) -> str:
    out = [
        "# fingertrack performance (SPEC 12)",
        "",
        f"Written by `python benches/bench.py{' ' + ' '.join(argv) if argv else ''}` "
        f"in {seconds:.0f} s"
        + (" (--quick: small sizes, the figures are not the SPEC ones)" if cfg.quick else "")
        + ". Times are the minimum (and median) of repeats; noise = median / min - 1. The "
        "machine is shared: read the figures as ratios measured in the same run, with the load "
        "average beside them.",
        "",
        "## Machine",
        "",
        *table(["", ""], [[k, v] for k, v in machine.items()]),
        "",
        "## Summary",
        "",
        *table(
            ["figure", "measured", "goal", "status", "note"],
            [[g.name, g.measured, g.goal, met_text(g.met), g.note] for g in rep.goals],
        ),
        "",
    ]
    for title, lines in rep.sections:
        out += [f"## {title}", "", *lines, ""]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    ap.add_argument("--quick", action="store_true", help="small sizes, a few seconds (for tests)")
    ap.add_argument(
        "--max-n",
        type=int,
        default=None,
        help="largest n of the growth figure (default 10^7; --quick 10^4)",
    )
    ap.add_argument(
        "--out", type=Path, default=ROOT / "benches" / "RESULTS.md", help="the Markdown report"
    )
    ap.add_argument("--growth-json", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    raw_argv = list(sys.argv[1:] if argv is None else argv)
    quick = bool(args.quick)
    max_n = args.max_n or (10_000 if quick else 10_000_000)
    if max_n < 1000:
        ap.error("--max-n must be at least 1000")
    cfg = Config(
        quick=quick,
        max_n=max_n,
        min_time=0.002 if quick else 0.05,
        repeats=3 if quick else 7,
        timeit_number=500 if quick else 2_000,
        timeit_repeat=10 if quick else 60,
    )
    if args.growth_json:
        # the child of `one_thread_growth`: best times, one JSON line
        times = growth_times(sizes(1000, max_n), cfg)
        print(json.dumps({k: [[n, tm.best] for n, tm, _ in v] for k, v in times.items()}))
        return 0
    start = time.perf_counter()
    load_before = load_average()
    when = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    rep = Report()
    print(f"fingertrack {ft.__version__}, {cpu_model()}, {cores()}, load {load_before}")

    figure_read_pass(rep, 10_000 if quick else 1_000_000, cfg)
    figure_growth(rep, sizes(1000, max_n), cfg)
    figure_methods(rep, sizes(1000, min(max_n, 10_000 if quick else 1_000_000)), 10_000, cfg)
    if quick:
        figure_all_pairs(rep, 1000, 100, budget=0.2, cfg=cfg)
    else:
        figure_all_pairs(rep, 10_000, 400, budget=20.0, cfg=cfg)
    figure_batch(
        rep, [1_000, 10_000] if quick else [100_000, 1_000_000], 1_000 if quick else 20_000, cfg
    )
    figure_overhead(rep, cfg)

    seconds = time.perf_counter() - start
    machine = {
        "CPU": cpu_model(),
        "cores": cores(),
        "load average (1, 5, 15 min) before": load_before,
        "load average (1, 5, 15 min) after": load_average(),
        "date": when,
        "git commit": git_commit(),
        "fingertrack": ft.__version__,
        "Python": platform.python_version(),
        "numpy": np.__version__,
        "platform": platform.platform(),
    }
    text = render(rep, cfg, machine, raw_argv, seconds)
    profile = ROOT / "benches" / "PROFILE.md"  # the profiles of the missed goals (by hand)
    if profile.exists():
        text = text.rstrip() + "\n\n" + profile.read_text(encoding="utf-8").strip()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text + "\n", encoding="utf-8")
    print("\n## Summary")
    w = max(len(g.name) for g in rep.goals)
    for g in rep.goals:
        print(f"{g.name:<{w}}  {g.measured:>16}  goal {g.goal:<16} {met_text(g.met)}")
    print(
        f"\nload average before {load_before}, "
        f"after {machine['load average (1, 5, 15 min) after']}; "
        f"{seconds:.0f} s; written to {args.out}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
