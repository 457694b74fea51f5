"""In-process against a dask LocalCluster (SCHEDULER=local:N), same photos, same run.

    python bench/scheduler.py                    # 200 photos of 640x480, in-process vs local:2
    python bench/scheduler.py --photos 60 --size 800 600 --workers 2 3

Each run is a fresh interpreter, so the cluster's start and stop are in its wall time. Prints the
wall time, stage times, photos/s, the ratio to in-process and the two mosaics' difference (shift by
phase correlation, in output pixels = GSD, and the accuracy against the simulator's truth). Asserts
nothing; on a shared machine the figures are noisy, the same-run ratio less so.
"""
from __future__ import annotations

import argparse
import json
import math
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", type=int, default=200)
    ap.add_argument("--size", type=int, nargs=2, default=(640, 480), metavar=("W", "H"))
    ap.add_argument("--workers", type=int, nargs="+", default=[2], help="N of each local:N to run")
    args = ap.parse_args()
    lines = max(2, round(math.sqrt(args.photos / 4)))
    per_line = max(2, round(args.photos / lines))
    work = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-sched-"))
    flight = work / "flight"
    sim = _child(SIMULATE, str(lines), str(per_line), str(flight),
                 json.dumps({"width": args.size[0], "height": args.size[1], "seed": 3}))
    if "error" in sim:
        raise SystemExit(f"simulation failed: {sim['error']}")
    n = sim["frames"]
    print(f"{n} photos of {args.size[0]}x{args.size[1]} ({lines} lines), {work}")
    runs = [("in-process", "")] + [(f"local:{k}", f"local:{k}") for k in args.workers]
    base = None
    for name, scheduler in runs:
        out = work / f"mosaic_{name.replace(':', '')}.tif"
        res = _child(RUN, str(flight), str(out), scheduler)
        if "error" in res:
            print(f"{name:>11}: failed: {res['error']}")
            continue
        stages = "  ".join(f"{k} {v:.1f}" for k, v in res["timings"].items())
        ratio = "" if base is None else f"  x{res['wall_s'] / base['wall_s']:.2f} of in-process wall"
        print(f"{name:>11}: wall {res['wall_s']:.1f} s (build {res['seconds']:.1f} s), {n / res['wall_s']:.2f} photos/s, "
              f"placed {res['placed']}, relative error {res['relative_gsd']:.3f} GSD{ratio}\n{'':>13}stages: {stages}")
        if base is None:
            base = {**res, "out": out}
        else:
            diff = _child(SHIFT, str(out), str(base["out"]))
            print(f"{'':>13}vs in-process: shift {diff.get('shift_px', float('nan')):.3f} GSD, origin "
                  f"{diff.get('origin_px', float('nan')):.3f} GSD, identical pixels {diff.get('same_pixels', 0):.4f}")


if __name__ == "__main__":
    main()
