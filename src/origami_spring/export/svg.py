"""SVG crease pattern at true scale (1 user unit = 1 mm; ``width``/``height`` in mm).

Every line carries its class (``LINE_CLASSES``) and the sheet's colours and dashes; primary and secondary
creases also carry ``data-edge``, the topology edge id. Each ribbon's cut outline is one closed ``<polygon>``.
"""

from __future__ import annotations

from xml.sax.saxutils import escape

import numpy as np

from origami_spring.export.sheet import CUT, LINE_CLASSES, LINE_COLORS, LINE_DASHES_MM, PatternSheet

__all__ = ["STROKE_WIDTH_MM", "sheet_to_svg"]

#: Stroke width of every line, mm (hairline for cutters, visible in print).
STROKE_WIDTH_MM = 0.25


def _style(code: int) -> str:
    dash = LINE_DASHES_MM[code]
    extra = f' stroke-dasharray="{",".join(f"{d:g}" for d in dash)}"' if dash else ""
    return f'stroke="{LINE_COLORS[code]}" stroke-width="{STROKE_WIDTH_MM:g}" fill="none"{extra}'


def sheet_to_svg(sheet: PatternSheet) -> str:
    """The SVG document of ``sheet``; sheet y (up) becomes SVG y (down) by ``y' = ymax - y``."""
    xmin, ymin, xmax, ymax = (float(v) for v in sheet.bounds_mm)
    w, h = xmax - xmin, ymax - ymin

    def xy(p: np.ndarray) -> tuple[float, float]:
        return float(p[0] - xmin), float(ymax - p[1])

    def ends(seg: np.ndarray) -> str:
        (x1, y1), (x2, y2) = xy(seg[0]), xy(seg[1])
        return f'x1="{x1:.6f}" y1="{y1:.6f}" x2="{x2:.6f}" y2="{y2:.6f}"'

    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w:.6f}mm" height="{h:.6f}mm" '
        f'viewBox="0 0 {w:.6f} {h:.6f}">',
        f"<title>{escape(sheet.title())} crease pattern, 1 unit = 1 mm</title>",
        '<g id="cut">',
    ]
    for i, loop in zip(sheet.ribbons, sheet.outlines_mm, strict=True):
        pts = " ".join(f"{x:.6f},{y:.6f}" for x, y in (xy(p) for p in loop))
        out.append(f'<polygon class="cut" data-ribbon="{int(i)}" points="{pts}" {_style(CUT)}/>')
    out.append("</g>")
    out.append('<g id="creases">')
    for seg, code, edge in zip(sheet.crease_segments_mm, sheet.crease_class, sheet.crease_edge, strict=True):
        out.append(f'<line class="{LINE_CLASSES[code]}" data-edge="{int(edge)}" {ends(seg)} {_style(int(code))}/>')
    out.append("</g>")
    out.append('<g id="annotations" font-family="Helvetica, Arial, sans-serif" fill="#000000">')
    out.append(f'<line id="scale-bar" {ends(sheet.scale_bar_mm)} stroke="#000000" stroke-width="0.5"/>')
    for code, seg in sheet.legend:
        out.append(f'<line class="legend {LINE_CLASSES[code]}" {ends(seg)} {_style(code)}/>')
    for lab in sheet.labels:
        x, y = xy(np.array([lab.x_mm, lab.y_mm]))
        out.append(f'<text x="{x:.6f}" y="{y:.6f}" font-size="{lab.height_mm:g}">{escape(lab.text)}</text>')
    out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n"
