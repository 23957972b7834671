"""Design names, sizes, presets and bad input."""

from __future__ import annotations

import math

import pytest

from origami_spring import PAPER, Design, InvalidParameterError, Material, parse_type, type_name


@pytest.mark.parametrize(
    ("name", "k", "rig"),
    [("IOS-4", 2, False), ("rios-6", 3, True), ("IOS-10", 5, False), ("RIOS8", 4, True), (" ios-12 ", 6, False)],
)
def test_names_parse_both_ways(name: str, k: int, rig: bool) -> None:
    assert parse_type(name) == (k, rig)
    assert parse_type(type_name(k, rig)) == (k, rig)


@pytest.mark.parametrize("bad", ["IOS-5", "IOS-2", "IOS-0", "XIOS-4", "", "IOS-", 4])
def test_bad_names(bad: object) -> None:
    with pytest.raises(InvalidParameterError, match="type"):
        parse_type(bad)  # type: ignore[arg-type]


def test_size_by_r0_or_side() -> None:
    d = Design.from_type("IOS-6", r0_mm=12.0)
    assert d.side_mm == pytest.approx(12.0)
    d2 = Design.from_type("IOS-6", side_mm=12.0)
    assert d2.r0_mm == pytest.approx(12.0)
    assert Design.from_type("IOS-4").r0_mm == pytest.approx(10.0)


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [
        ({"r0_mm": 0.0}, "r0"),
        ({"r0_mm": -3.0}, "r0"),
        ({"side_mm": math.nan}, "side"),
        ({"r0_mm": 1.0, "side_mm": 1.0}, "r0/side"),
        ({"cells": 0}, "cells"),
        ({"cells": 2.5}, "cells"),
    ],
)
def test_bad_sizes(kwargs: dict[str, float], param: str) -> None:
    with pytest.raises(InvalidParameterError) as info:
        Design.from_type("IOS-4", **kwargs)  # type: ignore[arg-type]
    assert info.value.parameter == param


def test_material_defaults_are_the_papers_note_S3_S4() -> None:
    assert PAPER.youngs_modulus_MPa == 1738.3
    assert PAPER.poisson == 0.3
    assert PAPER.thickness_mm == 0.1
    with pytest.raises(InvalidParameterError, match="poisson"):
        Material(poisson=0.7)


@pytest.mark.parametrize(("name", "mass_g"), [("IOS-4", 0.398), ("IOS-6", 0.795), ("IOS-8", 1.075)])
def test_table_S3_masses_from_density_within_5_percent(name: str, mass_g: float) -> None:
    assert Design.from_type(name, r0_mm=10.0, cells=8).mass_g == pytest.approx(mass_g, rel=0.05)
