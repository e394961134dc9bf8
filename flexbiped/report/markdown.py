"""``report.md``: the same report as Markdown, for a terminal or a repository."""

from __future__ import annotations

from pathlib import Path

from flexbiped.report.document import (
    Block,
    Bullets,
    Claim,
    Clip,
    Code,
    Details,
    Figure,
    Links,
    Paragraph,
    Report,
    Table,
)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _block(b: Block) -> str:
    if isinstance(b, Paragraph):
        return f"> **Note:** {b.text}" if b.note else b.text
    if isinstance(b, Claim):
        return f"> **The paper:** {b.text}" + (f"\n>\n> *{b.reading}*" if b.reading else "")
    if isinstance(b, Bullets):
        return "\n".join(f"- {i}" for i in b.items)
    if isinstance(b, Table):
        lines = ["| " + " | ".join(_cell(h) for h in b.header) + " |",
                 "|" + "---|" * len(b.header)]
        lines += ["| " + " | ".join(_cell(c) for c in r) + " |" for r in b.rows]
        if b.caption:
            lines.append(f"\n*{b.caption}*")
        return "\n".join(lines)
    if isinstance(b, Figure):
        head = f"**{b.headline}**\n\n" if b.headline else ""
        return f"{head}![{b.headline or b.caption}]({b.src})\n\n*{b.caption}*"
    if isinstance(b, Details):
        return (f"<details><summary>{b.summary}</summary>\n\n```\n{b.text}\n```\n\n"
                "</details>")
    if isinstance(b, Clip):
        return f"- *{b.caption}*" if b.src is None else f"- [{b.caption}]({b.src})"
    if isinstance(b, Links):
        return " · ".join(f"[{t}]({h})" for t, h in b.items)
    if isinstance(b, Code):
        return f"```\n{b.text}\n```"
    raise TypeError(f"unknown block {type(b).__name__}")


def render(report: Report) -> str:
    """The report as Markdown text."""
    parts = [f"# {report.title}", "Contents: " + " · ".join(
        f"[{s.title.split(':')[0]}](#{s.id})" for s in report.sections)]
    for s in report.sections:
        parts.append(f'<a id="{s.id}"></a>\n\n## {s.title}')
        parts += [_block(b) for b in s.blocks]
    return "\n\n".join(parts) + "\n"


def write(report: Report, path: Path) -> Path:
    """Write ``report.md``."""
    path.write_text(render(report), encoding="utf-8")
    return path
