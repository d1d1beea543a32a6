"""Runs every ``python`` block of docs/errata.md's "Section 2 (grips and protocols)": each
erratum's counter-example or check must hold."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ERRATA = Path(__file__).resolve().parent.parent / "docs" / "errata.md"


def _section_two_blocks() -> list[tuple[str, str]]:
    text = ERRATA.read_text(encoding="utf-8")
    start = text.index("## Section 2 (grips and protocols)")
    nxt = text.find("\n## ", start + 1)
    section = text[start : nxt if nxt != -1 else len(text)]
    blocks = []
    title = ""
    for part in re.split(r"(?m)^(### .*)$", section):
        if part.startswith("### "):
            title = part[4:].strip()
            continue
        for code in re.findall(r"```python\n(.*?)```", part, flags=re.S):
            blocks.append((title, code))
    return blocks


BLOCKS = _section_two_blocks()


def test_every_item_has_a_snippet() -> None:
    titles = {t.split(".")[0] for t, _ in BLOCKS}
    assert titles == {str(k) for k in range(1, 9)}


@pytest.mark.parametrize(("title", "code"), BLOCKS, ids=[t.split(".")[0] for t, _ in BLOCKS])
def test_errata_snippet_runs(title: str, code: str) -> None:
    exec(compile(code, f"docs/errata.md: {title}", "exec"), {})
