"""Accuracy of the written orthomosaic under a user's conditions (issue 13), measured on its pixels.

    python bench/accuracy.py [--work DIR] [--altitude 1000] [--neighbours 3 7 15]
    python bench/accuracy.py --strips 31 32 33   # single strips: principal point held vs solved vs camera file

A flight of 40 photos in two lines (1600x1200, GSD 0.81 m at 1000 m), an unknown barrel lens
(k1 -0.12, k2 0.05), EXIF focal length 5 % long, 0.5 deg of hidden tilt, XMP attitude with 1 deg
of error, no camera file. Mosaicked with self-calibration (the default), without it, and with the
true camera file; then with NEIGHBOURS = 3, 7, 15. Prints figures; asserts nothing.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def _import_package() -> None:
    """The checkout importable as 'uavmosaic', whatever its folder is called."""
    folder = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-"))
    (folder / "uavmosaic").symlink_to(ROOT, target_is_directory=True)
    sys.path.insert(0, str(folder))


def flight(work: Path, altitude: float):
    """The unknown-lens flight, simulated once per work folder."""
    from uavmosaic.core import simulation as sim

    out = work / f"unknown_lens_{altitude:.0f}m"
    gsd = 0.81 * altitude / 1000.0
    cfg = sim.SimulationConfig(seed=3, width=1600, height=1200, altitude=altitude, lines=2, frames_per_line=20,
                               hfov_deg=2 * math.degrees(math.atan(gsd * 1600 / (2 * altitude))),
                               k1=-0.12, k2=0.05, k3=0.0, p1=0.0, p2=0.0, tilt_jitter_deg=0.5,
                               exif_focal_error=0.05, attitude_sigma_deg=1.0, buildings=20,
                               building_max_height_m=0.03 * altitude, terrain_relief_m=0.01 * altitude,
                               gcp_targets=0)
    if not (out / "truth" / "poses.json").exists():
        t = time.perf_counter()
        sim.run_simulation(cfg, out)
        print(f"simulated {out.name} in {time.perf_counter() - t:.0f} s")
    return sim.Truth.load(out), out


def run(out: Path, label: str, **kw) -> dict:
    """One build_orthomosaic run and its figures on the written raster."""
    from uavmosaic.core.camera.model import Camera
    from uavmosaic.core.georef.quality import raster_accuracy
    from uavmosaic.core.mosaic.config import MosaicConfig
    from uavmosaic.core.mosaic.pipeline import build_orthomosaic
    from uavmosaic.core.mosaic.report import MosaicReport
    from uavmosaic.core.simulation.evaluate import evaluate_mosaic

    tif = out / f"bench_{label}.tif"
    t = time.perf_counter()
    res = build_orthomosaic(MosaicConfig(images=str(out / "images"), output=str(tif), **kw))
    wall = time.perf_counter() - t
    acc = raster_accuracy(res.output, out / "truth" / "orthophoto.tif")
    report = MosaicReport.load(res.report)
    true = Camera.load(out / "truth" / "camera.json")
    second = evaluate_mosaic(res.report, out)
    return {"label": label, "s": wall, "pairs": len(report.pairs), "placed": res.placed, "acc": acc,
            "f_err": report.camera.fx / true.fx - 1, "k1_err": report.camera.k1 - true.k1,
            "report_rel_gsd": second.relative_rmse_gsd, "timings": res.timings,
            "calibration": (report.calibration or {}).get("reason") or ("solved" if report.calibration else "-")}


def strips(work: Path, seeds) -> None:
    """Single strips at 80 m (640x480, 12 photos, the simulator's default lens and GPS), no camera file:
    the principal point held at the centre (the default on one strip), solved as on a block, and the
    true camera file."""
    from uavmosaic.core import simulation as sim
    from uavmosaic.core.camera.model import Camera
    from uavmosaic.core.mosaic import solve
    from uavmosaic.core.mosaic.report import MosaicReport

    held = solve.hold_centre
    print(f"{'seed':>4} {'held rel GSD / abs m':>21} {'solved':>14} {'camera file':>14}  solved cx, cy (truth)")
    for seed in seeds:
        out = work / f"strip_{seed}"
        if not (out / "truth" / "poses.json").exists():
            sim.run_simulation(sim.SimulationConfig(lines=1, frames_per_line=12, seed=seed, width=640, height=480,
                                                    water=False), out)
        rows = []
        for label, hold, kw in (("held", held, {}), ("solved", lambda *a: False, {}),
                                ("camera", held, {"camera_file": str(out / "truth" / "camera.json")})):
            solve.hold_centre = hold
            rows.append(run(out, label, **kw))
        solve.hold_centre = held
        cam, true = MosaicReport.load(str(out / "bench_solved.json")).camera, Camera.load(out / "truth" / "camera.json")
        cells = [f"{r['acc'].relative_rmse_gsd:.2f} / {r['acc'].absolute_rmse_m:.2f}" for r in rows]
        print(f"{seed:>4} {cells[0]:>21} {cells[1]:>14} {cells[2]:>14}  {cam.cx:.0f}, {cam.cy:.0f} "
              f"({true.cx:.0f}, {true.cy:.0f})", flush=True)


def show(rows, mean_gps: float) -> None:
    print(f"{'run':<22} {'s':>5} {'pairs':>5} {'rel GSD':>7} {'abs m':>6} {'f err':>7} {'k1 err':>7} "
          f"{'report rel':>10}  calibration")
    for r in rows:
        a = r["acc"]
        print(f"{r['label']:<22} {r['s']:5.1f} {r['pairs']:5d} {a.relative_rmse_gsd:7.2f} {a.absolute_rmse_m:6.2f} "
              f"{100 * r['f_err']:+6.2f}% {r['k1_err']:+7.4f} {r['report_rel_gsd']:10.2f}  {r['calibration']}")
    print(f"(mean GPS error of the flight: {mean_gps:.2f} m; target absolute <= that + 1 GSD)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", default=str(Path(tempfile.gettempdir()) / "uavmosaic-bench-accuracy"))
    ap.add_argument("--altitude", type=float, default=1000.0)
    ap.add_argument("--neighbours", type=int, nargs="*", default=[3, 7, 15])
    ap.add_argument("--strips", type=int, nargs="*", metavar="SEED", help="only the single-strip table, these seeds")
    args = ap.parse_args()
    _import_package()
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    if args.strips:
        strips(work, args.strips)
        return
    truth, out = flight(work, args.altitude)
    err = np.array([np.subtract(f.gps_centre[:2], f.centre[:2]) for f in truth.frames])
    mean_gps = float(np.hypot(*err.mean(0)))
    rows = [run(out, "self-calibrated"), run(out, "EXIF, no lens model", self_calibration=False),
            run(out, "true camera file", camera_file=str(out / "truth" / "camera.json"))]
    show(rows, mean_gps)
    print("\nNEIGHBOURS (self-calibrated):")
    show([run(out, f"NEIGHBOURS={n}", neighbours=n) for n in args.neighbours], mean_gps)
    print("\nstage times of the self-calibrated run (s):", json.dumps({k: round(v, 2) for k, v in rows[0]["timings"].items()}))


if __name__ == "__main__":
    main()
