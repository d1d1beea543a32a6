"""``fingertrack batch``: many polygons, in parallel, streamed to a JSONL or CSV file.

The inputs are read lazily (:func:`fingertrack.io.iter_polygons`) and cut into chunks of at
most ``--chunk`` polygons and :data:`CHUNK_VERTICES` vertices; each chunk goes to
:func:`fingertrack.analyze_batch` as flat coordinates and ring offsets (the engine releases
the GIL and runs on ``--workers`` threads) while the next chunk is read, or, with
``--scheduler``, to :func:`fingertrack.dask.map_batch` on a dask cluster. At most a few
chunks are held at a time, so the memory does not grow with the number of polygons (only a
set of the ids of a CSV file, to check that its rows are contiguous). With ``--resume`` the
rows already written are read along with the inputs (a killed run wrote a prefix of them).
The rows are written in input order.
"""

from __future__ import annotations

import csv
import importlib
import itertools
import json
import shutil
import sys
from collections import Counter, deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import click
import numpy as np
from numpy.typing import NDArray

from fingertrack.analysis import BatchResult, analyze_batch
from fingertrack.cli._common import BATCH_FIELDS, _csv_cells, _json_row, _one_line, analysis_options
from fingertrack.errors import FingertrackError
from fingertrack.geometry import Polygon, as_coordinates
from fingertrack.io import Item, _error_text, expand_inputs, iter_file

__all__ = ["CHUNK_VERTICES", "EXIT_ABORTED", "EXIT_INTERRUPTED", "batch"]

#: The most vertices of one chunk (a polygon bigger than this is a chunk of its own).
CHUNK_VERTICES = 1_000_000

#: Exit status when the run stops before the end for a reason other than the data (the
#: output cannot be written, the dask scheduler fails): the rows written are complete.
EXIT_ABORTED = 3

#: Exit status after Ctrl-C (the rows written so far are complete; ``--resume`` continues).
EXIT_INTERRUPTED = 130

_Key = tuple[str, str]


class _Aborted(Exception):
    """The run cannot go on (not because of the data)."""


@dataclass
class _Chunk:
    """Rows of a chunk (filled in when its result comes back) and its engine input."""

    rows: list[dict[str, Any]] = field(default_factory=list)
    locations: list[str] = field(default_factory=list)
    slots: list[int] = field(default_factory=list)  # rows that go to the engine
    rings: list[NDArray[np.float64]] = field(default_factory=list)
    n_vertices: int = 0

    def add(self, item: Item) -> None:
        row: dict[str, Any] = dict.fromkeys(BATCH_FIELDS)
        row.update(id=item.id, source=item.source)
        error = item.error
        if error is None:
            data = item.data.vertices if isinstance(item.data, Polygon) else item.data
            try:
                ring = as_coordinates(data)
            except FingertrackError as e:
                error = _error_text(e, item.location)
            else:
                if (ring.ndim == 2 and ring.shape[1] == 2) or ring.size == 0:
                    ring = ring.reshape(-1, 2)
                    self.slots.append(len(self.rows))
                    self.locations.append(item.location)
                    self.rings.append(ring)
                    self.n_vertices += len(ring)
                else:  # a bad shape would spoil the whole chunk: the extension names it
                    error = _shape_error(ring, item.location)
        if error is not None:
            row.update(error=_one_line(error), seconds=0.0)
        self.rows.append(row)

    def engine_input(self) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """``(coords (N, 2) float64, offsets (M + 1,) int64)`` of the chunk's rings."""
        sizes = [len(r) for r in self.rings]
        coords = np.concatenate(self.rings) if self.rings else np.zeros((0, 2))
        offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
        np.cumsum(sizes, out=offsets[1:])
        self.rings = []  # the flat copy is all the engine needs
        return coords, offsets

    def finish(self, result: BatchResult) -> list[dict[str, Any]]:
        """The chunk's rows, completed with the engine's result."""
        if len(result) != len(self.slots):
            raise click.ClickException(
                f"the batch engine returned {len(result)} rows for {len(self.slots)} polygons"
            )
        messages = {r: (cls, msg) for r, cls, msg in result.errors}
        n, convex, n_pairs = result.n.tolist(), result.convex.tolist(), result.n_pairs.tolist()
        verdicts, seconds = result.verdicts(), result.seconds.tolist()
        rot, slack = result.rotation_per_lap.tolist(), result.slack.tolist()
        for r, slot in enumerate(self.slots):
            row = self.rows[slot]
            row["seconds"] = seconds[r]
            err = messages.get(r)
            if err is not None:
                row["error"] = _one_line(f"{err[0]}: {self.locations[r]}: {err[1]}")
                continue
            cycle = list(result.cycle(r))
            row.update(
                n=n[r],
                convex=convex[r],
                verdict=verdicts[r],
                cycle=cycle or None,
                rotation_per_lap=rot[r] if cycle else None,
                slack=slack[r] if cycle else None,
                n_pairs=n_pairs[r],
            )
        return self.rows


def _shape_error(ring: NDArray[np.float64], location: str) -> str:
    try:
        Polygon(ring)
    except FingertrackError as e:
        return _error_text(e, location)
    return f"InvalidInputError: {location}: not an (n, 2) array"  # pragma: no cover


def _chunks(items: Iterable[Item], skip: Callable[[Item], bool], size: int) -> Iterator[_Chunk]:
    chunk = _Chunk()
    for item in items:
        if skip(item):
            continue
        chunk.add(item)
        if len(chunk.rows) >= size or chunk.n_vertices >= CHUNK_VERTICES:
            yield chunk
            chunk = _Chunk()
    if chunk.rows:
        yield chunk


def _local_results(
    chunks: Iterable[_Chunk], workers: int | None, max_length: int, budget: int | None
) -> Iterator[list[dict[str, Any]]]:
    """Rows of each chunk, in order; the engine runs on a chunk while the next one is read."""
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="fingertrack-batch") as pool:
        pending: deque[tuple[_Chunk, Future[BatchResult]]] = deque()
        for chunk in chunks:
            coords, offsets = chunk.engine_input()
            future = pool.submit(
                analyze_batch, coords, offsets, workers, max_length=max_length, budget=budget
            )
            pending.append((chunk, future))
            if len(pending) > 1:
                done, result = pending.popleft()
                yield done.finish(result.result())
        while pending:
            done, result = pending.popleft()
            yield done.finish(result.result())


def _dask_results(
    chunks: Iterable[_Chunk], scheduler: str, max_length: int
) -> Iterator[list[dict[str, Any]]]:
    """Rows of each chunk, in order, computed on a dask cluster."""
    map_batch = _dask_map_batch()
    sent: deque[_Chunk] = deque()

    def inputs() -> Iterator[tuple[NDArray[np.float64], NDArray[np.int64]]]:
        for chunk in chunks:
            sent.append(chunk)
            yield chunk.engine_input()

    for result in map_batch(inputs(), scheduler=scheduler, max_length=max_length):
        yield sent.popleft().finish(result)


def _dask_map_batch() -> Any:
    try:
        module = importlib.import_module("fingertrack.dask")
    except ImportError as e:
        raise click.UsageError(
            f'--scheduler needs dask ({e}); install it with: pip install "fingertrack[dask]"'
        ) from None
    return module.map_batch


# ---------------------------------------------------------------------------- resuming
class _Previous:
    """The rows already in OUT (``--resume``), matched against the inputs as they are read
    again.

    A killed run wrote a prefix of the rows in input order, so OUT is read along with the
    inputs, one row at a time: the memory does not grow with OUT. When an input does not
    match the next row of OUT (other arguments, another order), the remaining rows' keys
    are loaded and matched by ``(source, id)`` (a key that occurs ``k`` times skips its
    first ``k`` occurrences).
    """

    def __init__(self, output: Path, suffix: str) -> None:
        self.skipped = 0
        self.failed = 0
        self.needs_header = True
        self._file: IO[bytes] | None = None
        self._rows: Iterator[tuple[_Key, bool]] = iter(())
        self._next: tuple[_Key, bool] | None = None
        self._rest: dict[_Key, deque[bool]] | None = None
        if not output.exists():
            return
        try:
            size = _cut_partial_line(output, suffix)
            self._file = output.open("rb")
        except OSError as e:
            raise click.UsageError(f"cannot resume from {output}: {e}") from None
        self.needs_header = size == 0
        self._rows = _keys(_lines_up_to(self._file, size), output, suffix)
        self._advance()

    def _advance(self) -> None:
        self._next = next(self._rows, None)
        if self._next is None:
            self.close()

    def skip(self, item: Item) -> bool:
        """Whether `item` already has its row in OUT (then it is counted, not analysed)."""
        key = (item.source, item.id)
        if self._rest is None:
            if self._next is None:
                return False
            if self._next[0] == key:
                self._count(self._next[1])
                self._advance()
                return True
            self._rest = {}  # the inputs left the order of OUT: match by key from now on
            for k, failed in itertools.chain([self._next], self._rows):
                self._rest.setdefault(k, deque()).append(failed)
            self._next = None
            self.close()
        flags = self._rest.get(key)
        if not flags:
            return False
        self._count(flags.popleft())
        return True

    def _count(self, failed: bool) -> None:
        self.skipped += 1
        self.failed += failed

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


def _cut_partial_line(output: Path, suffix: str) -> int:
    """Cut a last line left unfinished by a killed run off `output` (once its first line
    shows that it is an output of ``batch``); return the size left."""
    with output.open("r+b") as f:
        first = f.readline()
        if first:
            _check_first_line(first, output, suffix)
        size = f.seek(0, 2)
        end = size
        while end > 0:  # back to the last newline
            start = max(0, end - 65536)
            f.seek(start)
            block = f.read(end - start)
            k = block.rfind(b"\n")
            if k >= 0:
                end = start + k + 1
                break
            end = start
        if end < size:
            f.truncate(end)
    return end


def _check_first_line(line: bytes, output: Path, suffix: str) -> None:
    text = line.decode("utf-8", errors="replace")
    if suffix == ".csv":
        header = next(csv.reader([text]), [])
        ok = tuple(header) == BATCH_FIELDS or not line.endswith(b"\n")  # a cut header
    else:
        try:
            row = json.loads(text)
            ok = isinstance(row, dict) and "id" in row and "source" in row
        except ValueError:
            ok = not line.endswith(b"\n")  # a first row cut short
    if not ok:
        raise click.UsageError(f"cannot resume: {output} is not an output of fingertrack batch")


def _lines_up_to(f: IO[bytes], size: int) -> Iterator[str]:
    """The lines of the first `size` bytes of `f`."""
    read = 0
    for raw in f:
        read += len(raw)
        if read > size:
            return
        yield raw.decode("utf-8", errors="replace")


def _keys(lines: Iterator[str], output: Path, suffix: str) -> Iterator[tuple[_Key, bool]]:
    """``((source, id), failed)`` of each row of a ``batch`` output."""
    if suffix == ".csv":
        reader = csv.reader(lines)
        header = next(reader, None)
        if header is None:
            return
        if tuple(header) != BATCH_FIELDS:
            raise click.UsageError(
                f"cannot resume: {output} is not a CSV of fingertrack batch (header {header})"
            )
        at = {name: k for k, name in enumerate(header)}
        for cells in reader:
            if len(cells) != len(header):
                raise click.UsageError(
                    f"cannot resume: line {reader.line_num} of {output} is not a row of"
                    " fingertrack batch"
                )
            key = (cells[at["source"]], cells[at["id"]])
            yield key, cells[at["error"]] != ""
        return
    for k, line in enumerate(lines, start=1):
        try:
            row = json.loads(line)
            if not (isinstance(row, dict) and "id" in row and "source" in row):
                raise ValueError(line)
        except ValueError:
            raise click.UsageError(
                f"cannot resume: line {k} of {output} is not a row of fingertrack batch"
            ) from None
        yield (str(row["source"]), str(row["id"])), row.get("error") is not None


# ---------------------------------------------------------------------------- command
@click.command()
@click.argument("inputs", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Output file: .jsonl or .csv (one row per polygon).",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="Threads of the batch engine [default: all cores].",
)
@analysis_options
@click.option(
    "--chunk",
    type=click.IntRange(min=1),
    default=10000,
    show_default=True,
    help="Polygons per parallel batch (also at most 10^6 vertices).",
)
@click.option(
    "--resume",
    is_flag=True,
    help="Skip the polygons already in OUTPUT and append the others to it.",
)
@click.option(
    "--scheduler",
    metavar="ADDRESS",
    default=None,
    help='Run the chunks on a dask cluster (needs pip install "fingertrack[dask]").',
)
@click.option("-q", "--quiet", is_flag=True, help="No progress bar and no summary.")
def batch(
    inputs: tuple[Path, ...],
    output: Path,
    workers: int | None,
    id_field: str,
    max_length: int,
    budget: int | None,
    chunk: int,
    resume: bool,
    scheduler: str | None,
    quiet: bool,
) -> None:
    """Analyse every polygon of INPUT... (files, directories, or - for the standard input)
    at scale; stream one row per polygon to OUTPUT.

    A bad polygon never stops the batch: its row carries the error, naming the file and the
    line or feature. Exit status 0 when every polygon was analysed, 1 when some failed, 2
    for a usage error, 3 when the run stopped (output unwritable, scheduler failed), 130 when
    interrupted (rerun with --resume to finish).
    """
    suffix = output.suffix.lower()
    if suffix not in (".jsonl", ".csv"):
        raise click.UsageError(f"the output must end in .jsonl or .csv, got {output.name!r}")
    if scheduler is not None and budget is not None:
        raise click.UsageError("--budget is not available with --scheduler")
    if scheduler is not None and workers is not None:
        raise click.UsageError(
            "--workers sets the local engine's threads; with --scheduler the cluster's"
            " workers give the parallelism"
        )
    if scheduler is not None:
        _dask_map_batch()  # a usage error now if dask is missing, before any output
    previous = _Previous(output, suffix) if resume else None
    counts: Counter[str] = Counter()

    def skip(item: Item) -> bool:
        return previous is not None and previous.skip(item)

    target = output.resolve()
    files = [p for p in expand_inputs(inputs) if p.resolve() != target]  # never read OUTPUT

    def items() -> Iterator[Item]:
        for k, path in enumerate(files, start=1):
            counts["file"] = k
            yield from iter_file(path, id_field)

    chunks = _chunks(items(), skip, chunk)
    if scheduler is None:
        results = _local_results(chunks, workers, max_length, budget)
    else:
        results = _dask_results(chunks, scheduler, max_length)
    show_bar = not quiet and _stderr_is_terminal()
    mode = "a" if resume and output.exists() else "w"
    try:
        out = output.open(mode, encoding="utf-8", newline="")
    except OSError as e:
        raise click.UsageError(f"cannot write {output}: {e}") from None
    with out:
        write = _writer(out, suffix, header=mode == "w" or output.stat().st_size == 0)
        try:
            _run(results, write, out, counts, show_bar, len(files))
        except KeyboardInterrupt:
            out.flush()
            click.echo(
                f"\ninterrupted after {counts['rows']} new row(s); run the same command with"
                " --resume to finish",
                err=True,
            )
            sys.exit(EXIT_INTERRUPTED)
        except _Aborted as e:
            out.flush()
            click.echo(
                f"error: {e}; the {counts['rows']} new row(s) written are complete: run the"
                " same command with --resume to finish",
                err=True,
            )
            sys.exit(EXIT_ABORTED)
    if previous is not None:
        previous.close()
        counts["skipped"], counts["failed_before"] = previous.skipped, previous.failed
    failed = counts["failed"] + counts["failed_before"]
    total = counts["rows"] + counts["skipped"]
    if not quiet:
        resumed = f" ({counts['skipped']} already in {output})" if counts["skipped"] else ""
        click.echo(
            f"{total - failed} of {total} polygon(s) analysed{resumed}; wrote {output}", err=True
        )
    if failed:
        sys.exit(1)


def _stderr_is_terminal() -> bool:
    return sys.stderr.isatty()


def _writer(out: IO[str], suffix: str, header: bool) -> Callable[[dict[str, Any]], None]:
    if suffix == ".jsonl":

        def write_json(row: dict[str, Any]) -> None:
            out.write(_json_row(row) + "\n")

        return write_json
    writer = csv.writer(out, lineterminator="\n")
    if header:
        writer.writerow(BATCH_FIELDS)

    def write_csv(row: dict[str, Any]) -> None:
        writer.writerow(_csv_cells(row, BATCH_FIELDS))

    return write_csv


def _run(
    results: Iterable[list[dict[str, Any]]],
    write: Callable[[dict[str, Any]], None],
    out: IO[str],
    counts: Counter[str],
    show_bar: bool,
    n_files: int,
) -> None:
    from tqdm import tqdm

    # the size from shutil (tqdm's own probe gives -1 on some pseudo-terminals: no bar at all)
    size = shutil.get_terminal_size((80, 24))
    with tqdm(
        unit=" polygons",
        disable=not show_bar,
        file=sys.stderr,
        ncols=max(size.columns, 20),
        nrows=max(size.lines, 2),
    ) as bar:
        chunks = iter(results)
        while True:
            try:
                rows = next(chunks)
            except StopIteration:
                break
            except (KeyboardInterrupt, click.ClickException):
                raise
            except Exception as e:  # e.g. the dask scheduler is gone; never bad data
                raise _Aborted(f"the analysis stopped: {type(e).__name__}: {e}") from e
            try:
                for row in rows:
                    write(row)
                    counts["failed"] += row["error"] is not None
                out.flush()
            except OSError as e:  # e.g. the disk is full
                raise _Aborted(f"cannot write the output: {e}") from e
            counts["rows"] += len(rows)
            if n_files > 1:
                bar.set_description_str(f"file {counts['file']}/{n_files}", refresh=False)
            if counts["failed"]:
                bar.set_postfix(failed=counts["failed"], refresh=False)
            bar.update(len(rows))
