"""Classes 3 and 5 for measured curves: hostile CSV files and fit options give one line and exit 2 (or a
valid fit as strict JSON), never a traceback, a warning flood or a changed input; the size limits are the
ones ``fit --help`` states."""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.csvio import MAX_FIELD_BYTES, read_float_columns
from origami_spring.mechanics import fit_curve, force_N, preset_params


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        warnings.simplefilter("error")  # a RuntimeWarning is a failure, not a flood
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def _good_rows(n: int = 40) -> list[str]:
    d = Design.from_type("IOS-4")
    z = np.linspace(0.05, 0.8, n)
    return [f"{a:.6f},{b:.6f}" for a, b in zip(z, force_N(d, preset_params(d), z), strict=True)]


GOOD = _good_rows()
HOSTILE_CELLS = ["", " ", "nan", "NaN", "inf", "-inf", "1e400", "abc", "0x10", '"1.0"', "1,5", "\x00", "é", "1e-320"]
HOSTILE_CELLS += ["9" * (MAX_FIELD_BYTES + 10), " 0.5 ", "-0"]
HEADERS = ["z,force_N", "force_N,z", "length_mm,force_N", "\ufeffz,force_N", "z,force_N,extra", "Z,F", "", "z"]


@st.composite
def hostile_csv(draw: st.DrawFn) -> bytes:
    header = draw(st.sampled_from(HEADERS))
    rows = list(GOOD)
    for _ in range(draw(st.integers(0, 3))):
        i = draw(st.integers(0, len(rows) - 1))
        kind = draw(st.sampled_from(["cell", "fields", "drop"]))
        z, _, f = rows[i].partition(",")
        if kind == "cell":
            cell = draw(st.sampled_from(HOSTILE_CELLS))
            rows[i] = f"{cell},{f}" if draw(st.booleans()) else f"{z},{cell}"
        elif kind == "fields":
            rows[i] = draw(st.sampled_from([z, f"{z},{f},{f}", ""]))
        else:
            del rows[i]
    newline = draw(st.sampled_from(["\n", "\r\n"]))
    text = newline.join([header, *rows]) + (newline if draw(st.booleans()) else "")
    data = text.encode("utf-8")
    if draw(st.booleans()):
        data = data.replace(b"0.", draw(st.sampled_from([b"\xff.", b"0."])), 1)
    return data


@settings(max_examples=40, deadline=None)
@given(data=hostile_csv())
def test_hostile_csv_gives_a_fit_or_one_line(tmp_path_factory: pytest.TempPathFactory, data: bytes) -> None:
    path = tmp_path_factory.mktemp("csv") / "m.csv"
    path.write_bytes(data)
    code, out, err = _run(["fit", str(path), "IOS-4", "--json"])
    if code == 0:
        rec = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
        assert rec["points"] > 4 and np.isfinite(rec["z0"])
    else:
        assert code == EXIT_BAD_INPUT, (code, err)
        assert out == "" and len(err.strip().splitlines()) == 1 and err.startswith("origami-spring: error:"), err
        assert "Traceback" not in err and ("DATA.csv" in err or "--fix" in err), err
        assert len(err) < 600  # an oversized field is described, not echoed
    assert path.read_bytes() == data


def test_an_oversized_field_is_one_line_naming_its_line(tmp_path: Path) -> None:
    rows = list(GOOD)
    rows[7] = "0.3," + "x" * 5000
    path = tmp_path / "big_field.csv"
    path.write_text("\n".join(["z,force_N", *rows]) + "\n")
    code, _, err = _run(["fit", str(path), "IOS-4"])
    assert code == EXIT_BAD_INPUT and len(err.strip().splitlines()) == 1
    assert "big_field.csv line 9 column force_N: a field of 5000 bytes" in err


def test_text_cells_with_spaces_read_like_numbers(tmp_path: Path) -> None:
    plain = tmp_path / "plain.csv"
    plain.write_text("\n".join(["z,force_N", *GOOD]) + "\n")
    spaced = tmp_path / "spaced.csv"
    spaced.write_text("\n".join(["z, force_N", *(r.replace(",", ", ") + " " for r in GOOD)]) + "\n")
    a = read_float_columns(plain, ("z", "force_N"))
    b = read_float_columns(spaced, ("z", "force_N"))
    assert a["z"].size == len(GOOD) and np.array_equal(a["z"], b["z"]) and np.array_equal(a["force_N"], b["force_N"])


def test_a_bad_cell_deep_in_a_large_file_names_its_line(tmp_path: Path) -> None:
    """Beyond the first parse block (4 MiB) the line number still counts from the top of the file."""
    n = 400_000  # ~6 MB, two blocks
    path = tmp_path / "long.csv"
    body = b"".join([b"z,force_N\n", b"0.5,1.0\n" * (n - 1), b"0.5,oops\n"])
    path.write_bytes(body)
    with pytest.raises(InvalidParameterError, match=f"long.csv line {n + 1} column force_N: 'oops'"):
        read_float_columns(path, ("z", "force_N"))


def _help_text(argv: list[str]) -> str:
    _, out, _ = _run([*argv, "--help"])
    return " ".join(re.sub(r"[│╭╮╰╯─]", " ", out).split())


def test_fit_row_limit_from_help_is_enforced_before_parsing(tmp_path: Path) -> None:
    limit = int(re.search(r"at most (\d+) rows", _help_text(["fit"])).group(1))  # type: ignore[union-attr]
    path = tmp_path / "too_long.csv"
    with path.open("wb") as fh:  # limit + 1 rows, the last one not even a number: refused from the count
        fh.write(b"z,force_N\n")
        block = b"0.5,1\n" * 1_000_000
        for _ in range((limit + 1) // 1_000_000):
            fh.write(block)
        fh.write(b"0.5,1\n" * ((limit + 1) % 1_000_000 - 1) + b"0.5,oops\n")
    code, _, err = _run(["fit", str(path), "IOS-4"])
    assert code == EXIT_BAD_INPUT and len(err.strip().splitlines()) == 1
    assert f"{limit + 1} rows" in err and f"at most {limit} points" in err, err
    with pytest.raises(InvalidParameterError, match=f"at most {limit} points"):
        fit_curve(Design.from_type("IOS-4"), np.zeros(limit + 1), np.zeros(limit + 1))


def test_fit_file_size_limit_from_help(tmp_path: Path) -> None:
    mib = int(re.search(r"and (\d+) MiB", _help_text(["fit"])).group(1))  # type: ignore[union-attr]
    path = tmp_path / "huge.csv"
    with path.open("wb") as fh:  # sparse: the size is refused from stat, nothing is read
        fh.write(b"z,force_N\n0.5,1\n")
        fh.truncate(mib * 2**20 + 1)
    code, _, err = _run(["fit", str(path), "IOS-4"])
    assert code == EXIT_BAD_INPUT and f"at most {mib} MiB" in err, err


@pytest.fixture(scope="module")
def good_csv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("fit") / "good.csv"
    path.write_text("\n".join(["z,force_N", *GOOD]) + "\n")
    return path


hostile_number = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "1e-200", "-0", "0", "1e6", "abc", ""]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
)


@settings(max_examples=40, deadline=None)
@given(flag=st.sampled_from(["--r0", "--side", "--cells", "--fix"]), value=hostile_number, data=st.data())
def test_fit_hostile_options_exit_2_or_strict_json(good_csv: Path, flag: str, value: str, data: st.DataObject) -> None:
    before = hashlib.sha256(good_csv.read_bytes()).hexdigest()
    if flag == "--fix":
        value = data.draw(st.sampled_from(["z0", "k_c", "k_F", "k_B", "k_q", ""])) + "=" + value
    code, out, err = _run(["fit", str(good_csv), "IOS-4", "--json", flag, value])
    if code == 0:
        rec = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
        assert all(np.isfinite(rec[k]) for k in ("z0", "k_c_N_per_mm", "rmse_N"))
    else:
        assert code == EXIT_BAD_INPUT, (flag, value, code, err)
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
        assert flag in err or "DATA.csv" in err, err
    assert hashlib.sha256(good_csv.read_bytes()).hexdigest() == before
