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
    """The paper's claim about a figure, quoted as the paper's."""

    text: str


@dataclass
class Table:
    header: list[str]
    rows: list[list[str]]
    caption: str = ""


@dataclass
class Figure:
    src: str  # relative to the report
    caption: str


@dataclass
class Clip:
    src: str | None  # relative to the report; None: missing, the caption says why
    caption: str


@dataclass
class Links:
    items: list[tuple[str, str]]  # (text, relative href)


@dataclass
class Code:
    text: str


Block = Paragraph | Bullets | Claim | Table | Figure | Clip | Links | Code


@dataclass
class Section:
    id: str
    title: str
    blocks: list[Block] = field(default_factory=list)


@dataclass
class Report:
    title: str
    sections: list[Section]
