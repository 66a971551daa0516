"""The code of the README and of docs/*.md, as a reader meets it: Python blocks (each followed,
optionally, by a ```text block of what it prints), shell blocks of ``gapath`` commands, and
```text transcripts of a ``$ gapath ...`` command. Used by tests/test_docs.py (each block run
alone in a fresh interpreter, its output compared) and by docs/make_figures.py (which rewrites
the outputs and transcripts from what the code prints now)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\w*)\n(.*?)^```\n", flags=re.S | re.M)
#: Words that mark a synopsis line (a placeholder to fill in) rather than a command to run.
PLACEHOLDER = re.compile(r"\[|\b[A-Z][A-Z_.]{2,}\b|tcp://|--scheduler")
#: Transcript lines whose value is the machine's (a time), compared by their label only.
MACHINE_LINE = re.compile(r"^(time|latency)\b")


@dataclass
class Block:
    page: Path
    line: int  # 1-based line of the opening fence
    lang: str
    code: str
    output: Optional[str] = None  # the ```text block right after a Python block
    output_span: Optional[tuple] = None  # its (start, end) offsets in the page's text

    @property
    def where(self) -> str:
        return f"{self.page.relative_to(ROOT)}:{self.line}"


def blocks(page: Path) -> List[Block]:
    """The page's fenced blocks, a Python block's output attached to it."""
    text = page.read_text(encoding="utf-8")
    found: List[Block] = []
    prev_end, prev = -1, None
    for m in FENCE.finditer(text):
        lang, body = m.group(1), m.group(2)
        line = text.count("\n", 0, m.start()) + 1
        between = text[prev_end : m.start()] if prev is not None else "x"
        if (
            lang == "text"
            and prev is not None
            and prev.lang == "python"
            and between.strip() == ""
            and not body.startswith("$ ")
        ):
            prev.output, prev.output_span = body, (m.start(2), m.end(2))
        else:
            prev = Block(page, line, lang, body)
            found.append(prev)
        prev_end = m.end()
    return found


def all_blocks() -> List[Block]:
    return [b for page in PAGES for b in blocks(page)]


def python_blocks() -> List[Block]:
    return [b for b in all_blocks() if b.lang == "python"]


def transcripts() -> List[Block]:
    """```text blocks that begin with ``$ gapath ...``: a command and what it prints."""
    return [b for b in all_blocks() if b.lang == "text" and b.code.startswith("$ gapath ")]


def shell_commands() -> List[tuple]:
    """(block, command) for each runnable ``gapath`` line of the shell blocks."""
    out = []
    for b in all_blocks():
        if b.lang != "sh":
            continue
        for line in b.code.splitlines():
            line = line.split("  #")[0].strip()
            if line.startswith("gapath ") and not PLACEHOLDER.search(line):
                out.append((b, line))
    return out


def comparable(text: str) -> List[str]:
    """A transcript's lines as compared: machine-dependent values (times) reduced to the label."""
    lines = []
    for line in text.rstrip("\n").splitlines():
        m = MACHINE_LINE.match(line)
        lines.append(m.group(1) if m else line.rstrip())
    return lines
