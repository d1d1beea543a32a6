"""``fingertrack draw``, ``fingertrack animate`` and ``fingertrack random`` (SPEC 10).

Bad data (an unreadable file, an invalid polygon, no robust cycle to animate, ffmpeg
missing for ``.mp4``) gives ``error: ...`` on stderr and exit status 1; a usage error (an
unsupported suffix, an index or id that the file does not hold) gives status 2. Never a
traceback.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, NoReturn

import click

from fingertrack.errors import FingertrackError
from fingertrack.geometry import Polygon

__all__ = ["animate_command", "draw_command", "random_command"]

_FIGURE_SUFFIXES = (".png", ".svg", ".pdf")
_ANIMATION_SUFFIXES = (".gif", ".html", ".mp4")


def _fail(message: str) -> NoReturn:
    click.echo(f"error: {message}", err=True)
    sys.exit(1)


def _suffix(ctx: click.Context, param: click.Parameter, value: Path) -> Path:
    allowed = _FIGURE_SUFFIXES if ctx.command.name == "draw" else _ANIMATION_SUFFIXES
    if value.suffix.lower() not in allowed:
        raise click.BadParameter(
            f"{value.name!r} has an unsupported suffix: use one of {', '.join(allowed)}"
        )
    return value


def _choose(file: Path, index: int | None, ident: str | None, id_field: str) -> tuple[str, Polygon]:
    """The polygon of `file` chosen by `index` or `ident` (the first by default)."""
    from fingertrack.io import read_polygons

    if index is not None and ident is not None:
        raise click.UsageError("give --index or --id, not both")
    items = read_polygons(file, id_field)
    if len(items) == 1 and items[0].error is not None and items[0].id == str(file):
        _fail(items[0].error)
    if ident is not None:
        chosen = [it for it in items if it.id == ident]
        if not chosen:
            ids = ", ".join(it.id for it in items[:10]) + (", ..." if len(items) > 10 else "")
            raise click.BadParameter(f"{file} holds no polygon with id {ident!r} (ids: {ids})")
        item = chosen[0]
    else:
        k = 0 if index is None else index
        if not 0 <= k < len(items):
            raise click.BadParameter(
                f"{file} holds {len(items)} polygon(s): --index must be in [0, {len(items)})"
            )
        if index is None and len(items) > 1:
            click.echo(
                f"note: {file} holds {len(items)} polygons; using the first "
                "(choose with --index or --id)",
                err=True,
            )
        item = items[k]
    if item.error is not None:
        _fail(f"{item.id}: {item.error}")
    try:
        return item.id, Polygon(item.data)
    except FingertrackError as e:
        _fail(f"{item.id}: {type(e).__name__}: {e}")


def _shadows(text: str) -> Any:
    t = text.strip().lower()
    if t in ("", "none"):
        return None
    if t in ("all", "cycle"):
        return t
    try:
        return [int(x) for x in t.replace(" ", "").split(",") if x]
    except ValueError:
        raise click.BadParameter(
            f"expected none, all, cycle or edge indices like 0,2,4, got {text!r}",
            param_hint="--shadows",
        ) from None


_select_options = [
    click.option("--index", type=int, default=None, help="Which polygon of the file (from 0)."),
    click.option("--id", "ident", default=None, help="Which polygon of the file, by its id."),
    click.option(
        "--id-field",
        default="id",
        show_default=True,
        help="GeoJSON property naming a feature that has no id.",
    ),
    click.option(
        "--max-length",
        default=9,
        show_default=True,
        type=click.IntRange(1, 64),
        help="Longest cycle searched.",
    ),
]


def _with_select(f: Any) -> Any:
    for option in reversed(_select_options):
        f = option(f)
    return f


@click.command("draw")
@click.argument("file", type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    callback=_suffix,
    help="The figure: .png, .svg or .pdf.",
)
@_with_select
@click.option(
    "--shadows",
    default="none",
    show_default=True,
    help="Edges whose shadows are filled: none, all, cycle, or indices like 0,2.",
)
@click.option(
    "--extended-shadow/--no-extended-shadow",
    default=True,
    show_default=True,
    help="Mark the normal exits (the extra vertices of the extended shadow polygon).",
)
@click.option("--pairs/--no-pairs", default=True, show_default=True, help="The pairing graph.")
@click.option("--cycle/--no-cycle", default=True, show_default=True, help="The robust cycle.")
@click.option(
    "--step",
    default=0,
    show_default=True,
    type=click.IntRange(0),
    help="The cycle step whose grip circle and fingers are drawn.",
)
@click.option("--title", default=None, help="Figure title (default: the verdict and cycle).")
@click.option(
    "--dpi", default=150, show_default=True, type=click.IntRange(10, 1200), help="PNG resolution."
)
@click.option(
    "--size",
    nargs=2,
    type=click.FloatRange(1.0, 50.0),
    default=(8.0, 6.0),
    show_default=True,
    help="Width and height in inches.",
)
def draw_command(
    file: Path,
    output: Path,
    index: int | None,
    ident: str | None,
    id_field: str,
    max_length: int,
    shadows: str,
    extended_shadow: bool,
    pairs: bool,
    cycle: bool,
    step: int,
    title: str | None,
    dpi: int,
    size: tuple[float, float],
) -> None:
    """Draw the polygon of FILE: edges, shadows, pairing graph and robust cycle."""
    from fingertrack.analysis import analyze
    from fingertrack.plot import draw_file

    name, P = _choose(file, index, ident, id_field)
    chosen = _shadows(shadows)
    try:
        a = analyze(P, max_length=max_length)
        draw_file(
            P,
            output,
            size=size,
            dpi=dpi,
            analysis=a,
            shadows=chosen,
            extended_shadow=extended_shadow,
            pairs=pairs,
            cycle=cycle,
            step=step,
            title=title if title is not None else f"{name}: {_verdict(a)}",
        )
    except FingertrackError as e:
        _fail(f"{name}: {type(e).__name__}: {e}")
    except OSError as e:
        _fail(f"cannot write {output}: {e}")
    click.echo(f"wrote {output}")


def _verdict(a: Any) -> str:
    if a.cycle is None:
        return f"{a.verdict} ({a.reason})"
    return f"{a.verdict}, robust {len(a.cycle)}-cycle {list(a.cycle.edges)} ({a.cycle.direction})"


@click.command("animate")
@click.argument("file", type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    callback=_suffix,
    help="The animation: .gif, .html or .mp4 (needs ffmpeg, or the fingertrack[mp4] extra).",
)
@_with_select
@click.option(
    "--laps", default=1, show_default=True, type=click.IntRange(1, 100), help="Laps of the cycle."
)
@click.option(
    "--fps", default=20, show_default=True, type=click.IntRange(1, 120), help="Frames per second."
)
@click.option(
    "--samples-per-step",
    default=24,
    show_default=True,
    type=click.IntRange(2, 1000),
    help="Frames per step (one more for the last).",
)
@click.option(
    "--dpi",
    default=90,
    show_default=True,
    type=click.IntRange(10, 600),
    help="Resolution (the frames are 5 x 5 inches).",
)
def animate_command(
    file: Path,
    output: Path,
    index: int | None,
    ident: str | None,
    id_field: str,
    max_length: int,
    laps: int,
    fps: int,
    samples_per_step: int,
    dpi: int,
) -> None:
    """Animate a robust rotation of the polygon of FILE (its certified cycle, replayed)."""
    from fingertrack.analysis import analyze
    from fingertrack.plot import animate

    name, P = _choose(file, index, ident, id_field)
    try:
        a = analyze(P, max_length=max_length)
        if a.cycle is None:
            _fail(f"{name}: no robust cycle to animate: {a.verdict} ({a.reason}): {a.reason_text}")
        animate(P, a.cycle, output, fps=fps, laps=laps, samples_per_step=samples_per_step, dpi=dpi)
    except FingertrackError as e:
        _fail(f"{name}: {type(e).__name__}: {e}")
    except OSError as e:
        _fail(f"cannot write {output}: {e}")
    click.echo(f"wrote {output}")


@click.command("random")
@click.option("--n", "n", required=True, type=int, help="Number of vertices.")
@click.option(
    "--seed",
    default=None,
    type=click.IntRange(0, 2**64 - 1),
    help="Seed in [0, 2**64) (family random only).",
)
@click.option(
    "--family",
    type=click.Choice(["random", "arc", "pizza"]),
    default="random",
    show_default=True,
    help="random: a random convex polygon (Valtr); arc: an arc of short edges over a long "
    "edge; pizza: a pizza slice (SPEC 4-5's adversarial families).",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, allow_dash=True, path_type=Path),
    default=Path("-"),
    show_default=True,
    help="The JSON file ([[x, y], ...]); - for stdout.",
)
def random_command(n: int, seed: int | None, family: str, output: Path) -> None:
    """Write a convex polygon with N vertices as JSON [[x, y], ...]."""
    from fingertrack.geometry import arc_over_long_edge, pizza_slice, random_convex_polygon

    try:
        if family == "random":
            P = random_convex_polygon(n, seed=seed)
        elif family == "arc":
            P = arc_over_long_edge(n)
        else:
            P = pizza_slice(n)
    except FingertrackError as e:
        raise click.BadParameter(str(e), param_hint="--n") from None
    rows = [[int(x) if float(x).is_integer() else float(x) for x in p] for p in P.vertices.tolist()]
    text = json.dumps(rows) + "\n"
    if str(output) == "-":
        click.echo(text, nl=False)
        return
    try:
        output.write_text(text, encoding="utf-8")
    except OSError as e:
        _fail(f"cannot write {output}: {e}")
    click.echo(f"wrote {output} ({family}, n = {P.n})", err=True)
