"""DXF crease pattern for laser cutters and plotters (ezdxf), drawing units mm.

Layers: ``CUT`` (one closed LWPOLYLINE per ribbon outline, glue tab included), ``MOUNTAIN``,
``VALLEY`` (primary creases, one LINE each), ``SECONDARY_MOUNTAIN``, ``SECONDARY_VALLEY`` (RIOS
diagonals, dashed), ``LABELS`` (texts, legend and the 10 mm scale bar). A glue-tab fold is scored
like any mountain fold, so it goes on ``MOUNTAIN``. Layer colours follow the crease-pattern
convention (true colour red/blue/black).
"""

from __future__ import annotations

import io as _io

from origami_spring.export.sheet import (
    CUT,
    GLUE_FOLD,
    LINE_COLORS,
    MOUNTAIN,
    SECONDARY_MOUNTAIN,
    SECONDARY_VALLEY,
    VALLEY,
    PatternSheet,
)

__all__ = ["DXF_LAYERS", "LABEL_LAYER", "sheet_to_dxf"]

#: Line class code -> DXF layer.
DXF_LAYERS: dict[int, str] = {
    CUT: "CUT",
    MOUNTAIN: "MOUNTAIN",
    VALLEY: "VALLEY",
    SECONDARY_MOUNTAIN: "SECONDARY_MOUNTAIN",
    SECONDARY_VALLEY: "SECONDARY_VALLEY",
    GLUE_FOLD: "MOUNTAIN",
}
#: Layer of the texts, legend and scale bar.
LABEL_LAYER = "LABELS"
_ACI = {"#000000": 7, "#ff0000": 1, "#0000ff": 5}


def _rgb(hex_colour: str) -> tuple[int, int, int]:
    return int(hex_colour[1:3], 16), int(hex_colour[3:5], 16), int(hex_colour[5:7], 16)


def sheet_to_dxf(sheet: PatternSheet) -> str:
    """The DXF (R2010) text of ``sheet``; coordinates are the sheet's mm."""
    import ezdxf  # ~0.3 s: loaded when a DXF is written
    from ezdxf import units

    doc = ezdxf.new("R2010", setup=True)
    doc.units = units.MM
    doc.header["$MEASUREMENT"] = 1  # metric
    for code in (CUT, MOUNTAIN, VALLEY, SECONDARY_MOUNTAIN, SECONDARY_VALLEY):
        name = DXF_LAYERS[code]
        layer = doc.layers.add(name, color=_ACI[LINE_COLORS[code]])
        layer.rgb = _rgb(LINE_COLORS[code])
        if code in (SECONDARY_MOUNTAIN, SECONDARY_VALLEY):
            layer.dxf.linetype = "DASHED"
    doc.layers.add(LABEL_LAYER, color=8)
    msp = doc.modelspace()
    for loop in sheet.outlines_mm:
        msp.add_lwpolyline([(float(x), float(y)) for x, y in loop], close=True, dxfattribs={"layer": "CUT"})
    for seg, code in zip(sheet.crease_segments_mm, sheet.crease_class, strict=True):
        msp.add_line(tuple(map(float, seg[0])), tuple(map(float, seg[1])), dxfattribs={"layer": DXF_LAYERS[int(code)]})
    bar = sheet.scale_bar_mm
    msp.add_line(tuple(map(float, bar[0])), tuple(map(float, bar[1])), dxfattribs={"layer": LABEL_LAYER})
    for code, seg in sheet.legend:
        sample = msp.add_line(tuple(map(float, seg[0])), tuple(map(float, seg[1])), dxfattribs={"layer": LABEL_LAYER})
        sample.rgb = _rgb(LINE_COLORS[code])
    for lab in sheet.labels:
        msp.add_text(lab.text, height=lab.height_mm, dxfattribs={"layer": LABEL_LAYER}).set_placement(
            (lab.x_mm, lab.y_mm)
        )
    buf = _io.StringIO()
    doc.write(buf)
    return buf.getvalue()
