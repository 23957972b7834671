"""CLI ``eject``, ``crawl``, ``transform``: JSON contract names and one-line errors (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from origami_spring.cli import main


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:  # type: ignore[type-arg]
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)  # type: ignore[no-any-return]


def test_eject_json_names_both_variants(capsys: pytest.CaptureFixture[str]) -> None:
    rec = _json(capsys, ["eject", "RIOS-4", "--mu", "0.4", "--projectile-g", "0.5", "--json"])
    assert rec["mu"] == 0.4 and rec["projectile_g"] == 0.5
    assert rec["eq9"]["name"].startswith("Eq. 9 as printed")
    assert "ERRATA 13" in rec["energy"]["name"]
    assert rec["spring_mass_source"] == "Table S3"
    pos = _json(capsys, ["eject", "POS", "--json"])
    assert pos["type"] == "POS" and pos["spring_mass_g"] == 0.198
    rank = _json(capsys, ["eject", "ALL", "--json"])
    assert len(rank["ranking"]["eq9"]) == 7


def test_crawl_json_and_plot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "c.png"
    rec = _json(capsys, ["crawl", "IOS-8", "--cycles", "3", "--json", "--plot", str(png)])
    assert len(rec["u_over_z0"]["centre"]) == 4
    assert rec["cliff"]["gap_reach_mm"] > 0
    assert len(rec["energy_per_cycle_mJ"]) == 3
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    fit = _json(capsys, ["crawl", "IOS-8", "--cycles", "2", "--fit-free", "0.239,0.26,0.28", "--json"])
    assert 0 < fit["recovery_ratio"] < 1 and fit["recovery_ratio_source"].startswith("fitted")


def test_transform_json_lambda_lf_mm(capsys: pytest.CaptureFixture[str]) -> None:
    rec = _json(capsys, ["transform", "--side", "10", "--cells", "4", "--wheel-radius", "15", "--json"])
    assert rec["lambda_lf_mm"] == pytest.approx(96.4)
    assert rec["wheel_radius_mm"] == 15.0
    assert set(rec["theta_rad"]) == {"paper", "geometric"}


@pytest.mark.parametrize(
    ("argv", "word"),
    [
        (["eject", "IOS-4", "--mu", "-1"], "mu"),
        (["eject", "IOS-5"], "TYPE"),
        (["crawl", "IOS-8", "--cycles", "0"], "cycles"),
        (["crawl", "IOS-10"], "z0"),
        (["transform", "--wheel-radius", "0"], "--wheel-radius"),
        (["transform", "--r0", "10", "--side", "10"], "--r0/--side"),
        (["eject", "IOS-4", "--description", "fea"], "--description"),
    ],
)
def test_bad_input_one_line_exit_2(capsys: pytest.CaptureFixture[str], argv: list[str], word: str) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and word in err[0]


def test_help_states_the_library_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    """The CLI leaves these options unset (None) and the library supplies them; the help names their values."""
    from origami_spring.robots.ejector import DEFAULT_MU, DEFAULT_PROJECTILE_G
    from origami_spring.robots.transformer import DEFAULT_BOX_UNTIL_Z, DEFAULT_CAR_FROM_Z

    for command, values in (
        ("eject", (DEFAULT_MU, DEFAULT_PROJECTILE_G)),
        ("transform", (DEFAULT_BOX_UNTIL_Z, DEFAULT_CAR_FROM_Z)),
    ):
        assert main([command, "--help"]) == 0
        text = " ".join(capsys.readouterr().out.replace("│", " ").split())
        for v in values:
            assert f"default {v:g}" in text, (command, v)
