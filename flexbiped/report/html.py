"""``report.html``: one self-contained page (inline CSS); figures and clips beside it."""

from __future__ import annotations

import html
import re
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

CSS = """
body { font: 16px/1.5 system-ui, -apple-system, "Segoe UI", sans-serif; color: #222;
       max-width: 1060px; margin: 0 auto; padding: 1.5em; }
h1 { font-size: 1.6em; line-height: 1.25; }
h2 { border-bottom: 2px solid #ccd; padding-bottom: .2em; margin-top: 2em; }
nav { background: #f4f5f8; padding: .6em 1em; border-radius: 6px; font-size: .95em; }
nav a { margin-right: 1.1em; white-space: nowrap; }
blockquote { margin: 1em 0; padding: .6em 1em; background: #f6f3ea;
             border-left: 4px solid #c9a227; }
blockquote b { color: #8a6d00; }
.note { padding: .6em 1em; background: #fdecec; border-left: 4px solid #d33; }
figure { margin: 1.2em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: .9em; color: #555; }
.clips { display: flex; flex-wrap: wrap; gap: 1em; }
.clips figure { flex: 1 1 320px; margin: .4em 0; }
video, .clips img { width: 100%; background: #000; }
.missing { padding: 2em 1em; background: #eee; color: #555; font-size: .9em; }
table { border-collapse: collapse; margin: 1em 0; font-size: .9em; }
th, td { border: 1px solid #ccd; padding: .3em .5em; text-align: left; vertical-align: top; }
th { background: #eef0f5; }
caption { caption-side: bottom; font-size: .85em; color: #555; text-align: left; padding: .3em; }
code, pre { background: #f0f0f0; border-radius: 3px; padding: 0 .25em; }
pre { padding: .6em; overflow-x: auto; }
.table-wrap { overflow-x: auto; max-width: 100%; -webkit-overflow-scrolling: touch; }
.table-wrap table { margin: .4em 0; }
td.verdict-reproduced { background: #e7f5e9; }
td.verdict-not-reproduced { background: #fdecec; }
td.verdict-beyond { background: #eef2fb; }
.headline { display: block; font-weight: 600; color: #222; font-size: 1.05em;
             margin-bottom: .3em; }
.reading { display: block; margin-top: .3em; font-size: .9em; color: #5a4a00; }
details { margin: 1em 0; background: #f7f7f9; border: 1px solid #ddd; border-radius: 4px;
          padding: .3em .8em; }
summary { cursor: pointer; font-weight: 600; }
details pre { max-height: 32em; }
@media (max-width: 650px) {
  body { padding: .6em; font-size: 15px; }
  table { font-size: .82em; }
  th, td { padding: .2em .3em; }
  nav a { margin-right: .6em; }
}
"""


def _inline(text: str) -> str:
    """Escape, then turn `code` spans into <code>."""
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(text))


def _cell(text: str) -> str:
    """A table cell; a verdict (reproduced / not reproduced / beyond the paper) is tinted."""
    cls = next((c for prefix, c in (("reproduced", "verdict-reproduced"),
                                     ("not reproduced", "verdict-not-reproduced"),
                                     ("beyond the paper", "verdict-beyond"))
                if text.startswith(prefix)), None)
    return f'<td class="{cls}">{_inline(text)}</td>' if cls else f"<td>{_inline(text)}</td>"


def _block(b: Block) -> str:
    if isinstance(b, Paragraph):
        return f'<p class="note">{_inline(b.text)}</p>' if b.note else f"<p>{_inline(b.text)}</p>"
    if isinstance(b, Claim):
        reading = f'<span class="reading">{_inline(b.reading)}</span>' if b.reading else ""
        return f"<blockquote><b>The paper:</b> {_inline(b.text)}{reading}</blockquote>"
    if isinstance(b, Bullets):
        return "<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in b.items) + "</ul>"
    if isinstance(b, Table):
        head = "".join(f"<th>{_inline(h)}</th>" for h in b.header)
        body = "".join("<tr>" + "".join(_cell(c) for c in r) + "</tr>" for r in b.rows)
        cap = f"<caption>{_inline(b.caption)}</caption>" if b.caption else ""
        return (f'<div class="table-wrap"><table>{cap}<thead><tr>{head}</tr></thead>'
                f"<tbody>{body}</tbody></table></div>")
    if isinstance(b, Figure):
        head = f'<span class="headline">{_inline(b.headline)}</span>' if b.headline else ""
        alt = html.escape(b.headline or b.caption)
        return (f'<figure>{head}<img src="{html.escape(b.src)}" alt="{alt}" loading="lazy">'
                f"<figcaption>{_inline(b.caption)}</figcaption></figure>")
    if isinstance(b, Details):
        return (f"<details><summary>{_inline(b.summary)}</summary>"
                f"<pre><code>{html.escape(b.text)}</code></pre></details>")
    if isinstance(b, Clip):
        if b.src is None:
            media = f'<div class="missing">{_inline(b.caption)}</div>'
        elif b.src.endswith(".gif"):
            media = f'<img src="{html.escape(b.src)}" alt="{html.escape(b.caption)}">'
        else:
            poster = f' poster="{html.escape(b.poster)}"' if b.poster else ""
            media = (f'<video controls muted loop preload="metadata"{poster} '
                     f'src="{html.escape(b.src)}"></video>')
        cap = "" if b.src is None else f"<figcaption>{_inline(b.caption)}</figcaption>"
        return f"<figure>{media}{cap}</figure>"
    if isinstance(b, Links):
        return "<p>" + " · ".join(f'<a href="{html.escape(h)}">{html.escape(t)}</a>'
                                  for t, h in b.items) + "</p>"
    if isinstance(b, Code):
        return f"<pre><code>{html.escape(b.text)}</code></pre>"
    raise TypeError(f"unknown block {type(b).__name__}")


def render(report: Report) -> str:
    """The page as a string."""
    parts = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
             f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
             f"<title>{html.escape(report.title)}</title><style>{CSS}</style></head><body>",
             f"<h1>{html.escape(report.title)}</h1>",
             "<nav>" + " ".join(f'<a href="#{s.id}">{html.escape(s.title.split(":")[0])}</a>'
                               for s in report.sections) + "</nav>"]
    for s in report.sections:
        parts.append(f'<section id="{s.id}"><h2>{html.escape(s.title)}</h2>')
        blocks = list(s.blocks)
        i = 0
        while i < len(blocks):  # consecutive clips side by side
            if isinstance(blocks[i], Clip):
                j = i
                while j < len(blocks) and isinstance(blocks[j], Clip):
                    j += 1
                parts.append('<div class="clips">' + "".join(_block(b) for b in blocks[i:j])
                             + "</div>")
                i = j
            else:
                parts.append(_block(blocks[i]))
                i += 1
        parts.append("</section>")
    parts.append("</body></html>")
    return "\n".join(parts)


def write(report: Report, path: Path) -> Path:
    """Write ``report.html``."""
    path.write_text(render(report), encoding="utf-8")
    return path
