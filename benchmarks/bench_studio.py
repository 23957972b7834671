"""Studio latency in a real headless Chromium against the real server (``python benchmarks/bench_studio.py``).

1. Slider move -> new frame drawn: the ``input`` event's timestamp to the ``requestAnimationFrame`` that
   draws the new geometry (fetch of the frame and readouts, vertex update, render), median and p95 over
   50 moves, for IOS-8 with n = 8 (target < 50 ms) and n = 32. Baseline printed beside it, measured in the
   same page: the idle frame interval (consecutive requestAnimationFrame timestamps with no work).
2. "Simulate" click -> first streamed progress event and first streamed point (IOS-8, n = 1, 20 steps).
   Baseline beside it: the same solve called in this process, to its first converged increment and to its
   end (the server's overhead is the difference). The studio did not exist in v0.1.0, so the baselines are
   these in-run references, not the old release.

Runs are interleaved (n = 8, n = 32, n = 8, ...); the min of the per-round medians is reported too.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from studio_support import chromium, studio_server

MOVES = 50
ROUNDS = 3


def _pct(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, round(q * (len(s) - 1)))]


def _load(page: object, url: str, cells: int) -> None:
    page.goto(url)  # type: ignore[attr-defined]
    page.wait_for_function("window.studio && window.studio.ready === true", timeout=60_000)  # type: ignore[attr-defined]
    if cells != 8:
        page.fill("#cells", str(cells))  # type: ignore[attr-defined]
        page.dispatch_event("#cells", "change")  # type: ignore[attr-defined]
        page.wait_for_function(f"window.studio.mesh.header.cells === {cells}", timeout=60_000)  # type: ignore[attr-defined]


_MOVE = """async ([moves]) => {
  const S = window.studio, el = document.getElementById('z'), out = [];
  for (let i = 0; i < moves; i++) {
    const n = S.frameTimes.length;
    el.value = String(0.1 + 0.8 * ((i * 37) % moves) / moves);
    el.dispatchEvent(new Event('input', {bubbles: true}));
    while (S.frameTimes.length === n) await new Promise(r => setTimeout(r, 1));
    out.push(S.frameTimes[S.frameTimes.length - 1]);
  }
  return out;
}"""

_IDLE = """async ([count]) => {
  const t = [];
  await new Promise(done => {
    const f = ts => { t.push(ts); t.length > count ? done() : requestAnimationFrame(f); };
    requestAnimationFrame(f);
  });
  return t.slice(1).map((v, i) => v - t[i]);
}"""


def _solver_reference() -> tuple[float, float]:
    from origami_spring import Design, SolverOptions, build_model, simulate_stretch

    d = Design.from_type("IOS-8", cells=1)
    t0 = time.perf_counter()
    first: list[float] = []
    model = build_model(d)
    simulate_stretch(
        model,
        d.stretch_mm(0.5, model.z0),
        SolverOptions(steps=20),
        progress=lambda f: first.append(time.perf_counter() - t0) if not first else None,
    )
    return first[0] * 1e3, (time.perf_counter() - t0) * 1e3


def main() -> None:
    with studio_server() as url, chromium() as browser:
        page = browser.new_page(viewport={"width": 1400, "height": 900})
        medians: dict[int, list[float]] = {8: [], 32: []}
        allv: dict[int, list[float]] = {8: [], 32: []}
        idle: list[float] = []
        for _ in range(ROUNDS):
            for cells in (8, 32):
                _load(page, url, cells)
                times = page.evaluate(_MOVE, [MOVES])
                medians[cells].append(statistics.median(times))
                allv[cells].extend(times)
                idle.extend(page.evaluate(_IDLE, [30]))
        print(f"slider move -> frame drawn, {MOVES} moves x {ROUNDS} rounds (idle frame interval baseline)")
        print(f"  idle requestAnimationFrame interval: median {statistics.median(idle):.1f} ms")
        for cells in (8, 32):
            v = allv[cells]
            ratio = statistics.median(v) / statistics.median(idle)
            target = "  target < 50 ms" if cells == 8 else ""
            print(
                f"  IOS-8 n={cells:<3d} median {statistics.median(v):6.1f} ms  p95 {_pct(v, 0.95):6.1f} ms  "
                f"min of round medians {min(medians[cells]):6.1f} ms  ({ratio:.1f}x the idle frame){target}"
            )
        _load(page, url, 1)
        progress, point, ref_first, ref_total = [], [], [], []
        page.fill("#sim-steps", "20")
        for _ in range(ROUNDS):
            first, total = _solver_reference()
            ref_first.append(first)
            ref_total.append(total)
            page.click("#simulate")
            page.wait_for_function(
                "window.studio.sim.firstPoint !== null && "
                "document.querySelector('#sim-status').textContent.startsWith('done')",
                timeout=120_000,
            )
            progress.append(page.evaluate("window.studio.sim.firstProgress"))
            point.append(page.evaluate("window.studio.sim.firstPoint"))
        print("Simulate -> first streamed event, IOS-8 n=1, 20 steps (min of rounds; in-process solver beside it)")
        print(f"  first progress event {min(progress):7.1f} ms   in-process, first increment {min(ref_first):7.1f} ms")
        print(f"  first point          {min(point):7.1f} ms   in-process, whole path      {min(ref_total):7.1f} ms")


if __name__ == "__main__":
    main()
