"""The report as data: sections of blocks that the HTML and Markdown writers both render.

Building the content once and writing it twice keeps ``report.html`` and ``report.md`` the
same report. Text may hold ```code``` spans; nothing else is markup.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Paragraph:
    text: str
    note: bool = False  # a highlighted remark (quick run, a fall, a missing clip)


@dataclass
class Bullets:
    items: list[str]


@dataclass
class Claim:
    """The paper's claim about a figure, quoted as the paper's; ``reading``: how its names map
    onto ours (the paper's "proposed controller" is our ``paper`` gain set)."""

    text: str
    reading: str = ""


@dataclass
class Table:
    header: list[str]
    rows: list[list[str]]
    caption: str = ""


@dataclass
class Figure:
    src: str  # relative to the report
    caption: str
    headline: str = ""  # one line: what the figure shows (bold, above the caption)


@dataclass
class Clip:
    src: str | None  # relative to the report; None: missing, the caption says why
    caption: str
    poster: str | None = None  # a still frame shown before playback (PNG beside the video)


@dataclass
class Links:
    items: list[tuple[str, str]]  # (text, relative href)


@dataclass
class Code:
    text: str


@dataclass
class Details:
    """A collapsed block: ``summary`` shown, ``text`` (verbatim, e.g. a TOML file) on a click."""

    summary: str
    text: str


Block = Paragraph | Bullets | Claim | Table | Figure | Clip | Links | Code | Details


@dataclass
class Section:
    id: str
    title: str
    blocks: list[Block] = field(default_factory=list)


@dataclass
class Report:
    title: str
    sections: list[Section]
