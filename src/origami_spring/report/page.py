"""The self-contained ``index.html`` of the report: tables, embedded PNG figures, errata, summary.

Figures are embedded as base64 data URIs (and also written beside the page), so the file opens
from disk with no network and no other file.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass
from pathlib import Path

from origami_spring.report.table import ReportTable

__all__ = ["FigureEntry", "Section", "render_page"]

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:24px auto;max-width:1320px;
color:#222;line-height:1.4}
h1{font-size:1.6em;margin-bottom:4px} h2{border-bottom:2px solid #ccd;padding-bottom:3px;margin-top:34px}
table{border-collapse:collapse;margin:10px 0;font-size:12.5px} caption{text-align:left;font-weight:600;
padding:4px 0} th,td{border:1px solid #ccd;padding:3px 7px;vertical-align:top} th{background:#eef}
th.paper{background:#fde9d6} th.computed{background:#dcf0dc} tr:nth-child(even) td{background:#fafafd}
.note{font-size:12px;color:#555;margin-top:2px} img{max-width:100%;max-height:430px;height:auto;border:1px solid #ddd}
figure{margin:10px 12px 10px 0;display:inline-block;vertical-align:top;max-width:100%}
figcaption{font-size:12.5px;color:#444} .na{color:#a33;font-weight:600}
.summary li{margin:4px 0} .meta{color:#666;font-size:12.5px} nav a{margin-right:12px}
"""


@dataclass(frozen=True)
class FigureEntry:
    """A figure: PNG path (None when not available) and caption / status text."""

    path: Path | None
    caption: str


@dataclass(frozen=True)
class Section:
    """A section of the page: heading, intro text, tables and figures."""

    id: str
    title: str
    intro: str
    tables: tuple[ReportTable, ...] = ()
    figures: tuple[FigureEntry, ...] = ()


def _img(fig: FigureEntry) -> str:
    if fig.path is None:
        return f'<figure><p class="na">{html.escape(fig.caption)}</p></figure>'
    data = base64.b64encode(fig.path.read_bytes()).decode("ascii")
    return (
        f'<figure><img alt="{html.escape(fig.path.name)}" src="data:image/png;base64,{data}">'
        f"<figcaption>{html.escape(fig.caption)} (file: figures/{html.escape(fig.path.name)})</figcaption></figure>"
    )


def render_page(title: str, meta: str, summary: list[str], sections: list[Section]) -> str:
    """The whole HTML document as text."""
    nav = "".join(f'<a href="#{html.escape(s.id)}">{html.escape(s.title)}</a>' for s in sections)
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        f'<p class="meta">{html.escape(meta)}</p>',
        f"<nav>{nav}</nav>",
        '<h2 id="summary">What this reproduction finds</h2><ul class="summary">',
        *(f"<li>{html.escape(s)}</li>" for s in summary),
        "</ul>",
    ]
    for s in sections:
        parts.append(f'<h2 id="{html.escape(s.id)}">{html.escape(s.title)}</h2>')
        if s.intro:
            parts.append(f"<p>{html.escape(s.intro)}</p>")
        parts.extend(_img(f) for f in s.figures)
        parts.extend(t.to_html() for t in s.tables)
    parts.append("</body></html>")
    return "\n".join(parts)
