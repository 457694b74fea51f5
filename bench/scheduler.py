"""In-process against a dask LocalCluster (SCHEDULER=local:N), same photos, same run.

    python bench/scheduler.py                    # 200 photos of 640x480, in-process vs local:2
    python bench/scheduler.py --photos 60 --size 800 600 --workers 2 3
    python bench/scheduler.py --repeat 2 --flight /tmp/f200   # two interleaved rounds, flight kept
    python bench/scheduler.py --repeat 3 --flight /tmp/f200 --baseline /work/wt-old   # also an older checkout's local:N

Each run is a fresh interpreter, so the cluster's start and stop are in its wall time. Prints the
wall time, the CPU time of the run and all its processes (cluster workers included: the measure
other jobs on a shared machine disturb least), stage times, photos/s, the ratios to in-process and
the two mosaics' difference (shift by phase correlation, in output pixels = GSD, and the accuracy
against the simulator's truth). Asserts nothing; on a shared machine the figures are noisy, the
same-run ratio less so.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import resource
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from orthomosaic import SIMULATE, _child  # noqa: E402  (the shared child-process runner)

RUN = """
import json, sys, time
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.simulation.evaluate import evaluate_mosaic
flight, out, scheduler = sys.argv[1], sys.argv[2], sys.argv[3]
if __name__ == "__main__":
    t = time.perf_counter()
    r = build_orthomosaic(MosaicConfig(images=flight + "/images", output=out, camera_file=flight + "/truth/camera.json",
                                       scheduler=scheduler))
    dt = time.perf_counter() - t
    acc = evaluate_mosaic(r.report, flight)
    print(json.dumps({"seconds": dt, "placed": r.placed, "timings": r.timings, "relative_gsd": acc.relative_rmse_gsd}))
"""

SHIFT = """
import json, sys
import cv2, numpy as np, rasterio
ims = []
for p in sys.argv[1:3]:
    with rasterio.open(p) as src:
        ims.append((src.read(out_shape=(4, src.height, src.width)), src.transform))
(a, ta), (b, tb) = ims
grey = [cv2.cvtColor(np.ascontiguousarray(x[:3].transpose(1, 2, 0)), cv2.COLOR_RGB2GRAY).astype(np.float64)
        for x in (a, b)] if a.shape == b.shape else None
(dx, dy), _ = cv2.phaseCorrelate(*grey) if grey else ((float("nan"), float("nan")), 0)
print(json.dumps({"shift_px": float(np.hypot(dx, dy)), "origin_px": float(np.hypot(ta.c - tb.c, ta.f - tb.f) / tb.a),
                  "same_pixels": float(np.mean(a == b)) if a.shape == b.shape else 0.0}))
"""


def _timed(code: str, *args: str) -> dict:
    """_child() plus the CPU seconds (user + system) of the child and every process it waited for."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    res = _child(code, *args)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    res["cpu_s"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return res


def _from_checkout(code: str, checkout: Path) -> str:
    """`code` importing uavmosaic from `checkout` (linked from a fresh folder put first on sys.path;
    the cluster's workers get that folder from it)."""
    link_dir = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-base-"))
    (link_dir / "uavmosaic").symlink_to(checkout.resolve(), target_is_directory=True)
    return f"import sys; sys.path.insert(0, {str(link_dir)!r})\n" + code


def _simulate(photos: int, size, folder: Path) -> int:
    """A simulated flight of about `photos` photos in `folder`; returns the photo count."""
    lines = max(2, round(math.sqrt(photos / 4)))
    sim = _child(SIMULATE, str(lines), str(max(2, round(photos / lines))), str(folder),
                 json.dumps({"width": size[0], "height": size[1], "seed": 3}))
    if "error" in sim:
        raise SystemExit(f"simulation failed: {sim['error']}")
    return sim["frames"]


def _report(name: str, res: dict, n: int, load: float, base: dict) -> None:
    """One run's lines: wall, CPU, photos/s, accuracy, ratios to the in-process run of its round, stages."""
    stages = "  ".join(f"{k} {v:.1f}" for k, v in res["timings"].items())
    ratio = "" if base is res else (f"  x{res['wall_s'] / base['wall_s']:.2f} of in-process wall, "
                                    f"x{res['cpu_s'] / base['cpu_s']:.2f} of its CPU")
    print(f"{name:>13}: wall {res['wall_s']:.1f} s (build {res['seconds']:.1f} s), CPU {res['cpu_s']:.1f} s, "
          f"{n / res['wall_s']:.2f} photos/s, placed {res['placed']}, relative error {res['relative_gsd']:.3f} GSD"
          f"{ratio}\n{'':>15}stages: {stages}  (load average {load:.1f} before the run)")
    if base is not res:
        diff = _child(SHIFT, str(res["out"]), str(base["out"]))
        print(f"{'':>15}vs in-process: shift {diff.get('shift_px', float('nan')):.3f} GSD, origin "
              f"{diff.get('origin_px', float('nan')):.3f} GSD, identical pixels {diff.get('same_pixels', 0):.4f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", type=int, default=200)
    ap.add_argument("--size", type=int, nargs=2, default=(640, 480), metavar=("W", "H"))
    ap.add_argument("--workers", type=int, nargs="+", default=[2], help="N of each local:N to run")
    ap.add_argument("--repeat", type=int, default=1, help="rounds of in-process then each local:N (load varies)")
    ap.add_argument("--flight", help="a simulated flight folder to reuse (made there when absent)")
    ap.add_argument("--baseline", type=Path, help="another checkout (e.g. a worktree of an older commit) whose "
                    "local:N run too, in each round, before this one's")
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-sched-"))
    flight = Path(args.flight) if args.flight else work / "flight"
    n = len(list((flight / "images").iterdir())) if (flight / "images").is_dir() else \
        _simulate(args.photos, args.size, flight)
    print(f"{n} photos, {flight}; CPU = user + system seconds of the run's processes (workers included)")
    runs = [("in-process", "", RUN)]
    for k in args.workers:
        if args.baseline:
            runs.append((f"base local:{k}", f"local:{k}", _from_checkout(RUN, args.baseline)))
        runs.append((f"local:{k}", f"local:{k}", RUN))
    for round_ in range(args.repeat):
        base = None
        for name, scheduler, code in runs:
            out = work / f"mosaic_{name.replace(':', '').replace(' ', '_')}_{round_}.tif"
            load = os.getloadavg()[0]
            res = _timed(code, str(flight), str(out), scheduler)
            if "error" in res:
                print(f"{name:>13}: failed: {res['error']}")
                continue
            res["out"] = out
            base = base or res
            _report(name, res, n, load, base)


if __name__ == "__main__":
    main()
