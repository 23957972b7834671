"""Helpers of the studio tests: the real server in a subprocess and Debian's Chromium via Playwright.

Browser tests skip (loudly) when Chromium or Playwright is missing, unless
``ORIGAMI_SPRING_REQUIRE_BROWSER=1`` (set by ``.ci/run``), which turns the skip into a failure.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
REQUIRE_BROWSER = "ORIGAMI_SPRING_REQUIRE_BROWSER"
ARTIFACTS = Path(__file__).parent / "artifacts"
_URL = re.compile(r"(http://127\.0\.0\.1:\d+/)")


@contextlib.contextmanager
def studio_server(timeout_s: float = 60.0) -> Iterator[str]:
    """Start ``origami-spring studio --port 0`` and yield its URL; stopped (SIGTERM) afterwards."""
    proc = subprocess.Popen(
        [str(Path(sys.executable).with_name("origami-spring")), "studio", "--port", "0"],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert proc.stderr is not None
        deadline = time.monotonic() + timeout_s
        url = None
        while url is None and time.monotonic() < deadline:
            line = proc.stderr.readline()
            if not line and proc.poll() is not None:
                raise RuntimeError(f"studio server exited with {proc.returncode}")
            m = _URL.search(line)
            url = m.group(1) if m else None
        if url is None:
            raise RuntimeError("studio server printed no URL")
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _missing_browser() -> str | None:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the python package playwright is not installed"
    if shutil.which(CHROMIUM) is None:
        return f"Chromium is not installed at {CHROMIUM} (apt-get install chromium; `make test` does it as root)"
    return None


@contextlib.contextmanager
def chromium() -> Iterator[Any]:
    """A headless Chromium (Playwright ``Browser``), or a loud skip / a failure under REQUIRE_BROWSER."""
    why = _missing_browser()
    if why is not None:
        message = f"BROWSER TESTS SKIPPED: {why}"
        if os.environ.get(REQUIRE_BROWSER) == "1":
            pytest.fail(f"{message} ({REQUIRE_BROWSER}=1 requires them)", pytrace=False)
        sys.stderr.write(f"\n{'!' * 72}\n{message}\n{'!' * 72}\n")
        pytest.skip(message)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        try:
            yield browser
        finally:
            browser.close()
