"""Random flights as users fly them, mosaicked with the defaults and measured on the written raster.

    python bench/random_flights.py [--seeds 1 40] [--work DIR] [--checkout PATH] [--wide]

Each seed draws one simulated flight: photo size, flying height (40-400 m, or 50-1000 m with
--wide), field of view, lines and overlaps (sidelap down to 25-30 %), heading, yaw and tilt jitter,
an unknown lens, buildings up to 15-20 % of the height, terrain, water, GPS noise and bias, XMP
attitude error or none, a wrong EXIF focal length, and for a quarter of them no XMP at all.
No camera file. Prints per flight the frames placed, the pairs, the relative error of the written
GeoTIFF against the truth orthophoto (RMSE and median, in GSD; the RMSE takes in the lean of
buildings, the median is the placement), the absolute error, the CPU time and the lens used (solved,
or EXIF where self-calibration fell back); then the means.

`--checkout PATH` runs another checkout of the plugin on the same flights (the flights are
simulated once per work folder and seed): the same-run comparison of two versions. Asserts nothing.
"""
from __future__ import annotations

import argparse
import json
import math
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SIZES = [(640, 480), (800, 600), (960, 540), (640, 640), (1000, 750), (720, 480)]


def _import_package(checkout: Path) -> None:
    """`checkout` importable as 'uavmosaic', whatever its folder is called."""
    folder = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-"))
    (folder / "uavmosaic").symlink_to(checkout.resolve(), target_is_directory=True)
    sys.path.insert(0, str(folder))


def flight_config(seed: int, wide: bool) -> tuple:
    """(SimulationConfig keywords, whether the XMP is dropped) drawn from `seed`."""
    r = random.Random(seed)
    w, h = r.choice(SIZES)
    alt = float(r.choice([50, 80, 120, 200, 400, 1000] if wide else [40, 60, 80, 120, 200, 400]))
    cfg = dict(seed=100 + seed, width=w, height=h, altitude=alt, hfov_deg=r.uniform(45, 95) if wide else r.uniform(50, 85),
               lines=r.randint(2, 5 if wide else 4), frames_per_line=r.randint(5, 14) if wide else r.randint(6, 12),
               forward_overlap=r.uniform(0.55, 0.9) if wide else r.uniform(0.6, 0.85),
               sidelap=r.uniform(0.25, 0.75) if wide else r.uniform(0.3, 0.7), heading_deg=r.uniform(0, 360),
               yaw_jitter_deg=r.uniform(0, 8 if wide else 5), tilt_jitter_deg=r.uniform(0, 3 if wide else 2),
               k1=r.uniform(-0.2 if wide else -0.15, 0.05 if wide else 0.03), k2=r.uniform(-0.01 if wide else 0, 0.06 if wide else 0.04),
               k3=0.0, p1=r.uniform(-5e-4, 5e-4), p2=r.uniform(-5e-4, 5e-4), buildings=r.randint(0, 40),
               building_max_height_m=r.uniform(0, 0.15 if wide else 0.2) * alt,
               terrain_relief_m=r.uniform(0, 0.1 if wide else 0.05) * alt, water=r.random() < 0.4,
               gps_sigma_m=r.uniform(0.5, 5 if wide else 3), gps_bias_m=r.uniform(0, 5 if wide else 3),
               attitude_sigma_deg=r.uniform(0.3, 4 if wide else 3),
               exif_focal_error=r.uniform(-0.08, 0.08) if wide else r.uniform(-0.05, 0.05),
               xmp_attitude=r.random() < (0.7 if wide else 0.8), gcp_targets=0)
    return cfg, r.random() < 0.25


def simulate(work: Path, seed: int, wide: bool) -> Path:
    """The seed's flight under `work` (simulated once; XMP dropped where drawn)."""
    from uavmosaic.core import simulation as sim
    from uavmosaic.core.simulation.jpeg import drop_xmp

    cfg, no_xmp = flight_config(seed, wide)
    out = work / f"{'wide' if wide else 'flight'}_{seed}"
    if not (out / "truth" / "poses.json").exists():
        sim.run_simulation(sim.SimulationConfig(**cfg), out)
        if no_xmp:
            for p in (out / "images").glob("*.jpg"):
                drop_xmp(p)
    return out


def run(out: Path, label: str) -> dict:
    from uavmosaic.core.georef.quality import raster_accuracy
    from uavmosaic.core.mosaic.config import MosaicConfig
    from uavmosaic.core.mosaic.pipeline import build_orthomosaic

    tif = out / f"random_{label}.tif"
    cpu = time.process_time()
    try:
        res = build_orthomosaic(MosaicConfig(images=str(out / "images"), output=str(tif)))
    except Exception as exc:  # a bench reports a failed run and goes on
        return {"error": f"{type(exc).__name__}: {exc}"[:120]}
    cpu = time.process_time() - cpu
    acc = raster_accuracy(res.output, out / "truth" / "orthophoto.tif")
    report = json.loads(Path(res.report).read_text())
    calibration = report.get("calibration") or {}
    return {"placed": res.placed, "frames": len(report["frames"]), "pairs": len(report["pairs"]),
            "rel": acc.relative_rmse_gsd, "median": acc.relative_median_m / acc.gsd_m, "abs": acc.absolute_rmse_m,
            "cpu": cpu, "lens": "solved" if calibration.get("solved") else "EXIF" if calibration else "-"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, nargs=2, default=[1, 24], metavar=("FIRST", "LAST"))
    ap.add_argument("--work", default=str(Path(tempfile.gettempdir()) / "uavmosaic-bench-random"))
    ap.add_argument("--checkout", default=str(ROOT), help="the plugin checkout to run (default: this one)")
    ap.add_argument("--wide", action="store_true", help="wider ranges (50-1000 m, 25 %% sidelap, 5 lines)")
    args = ap.parse_args()
    _import_package(Path(args.checkout))
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    label = Path(args.checkout).resolve().name
    print(f"checkout {Path(args.checkout).resolve()}")
    print(f"{'seed':>4} {'placed':>7} {'pairs':>5} {'rel GSD':>7} {'median':>6} {'abs m':>6} {'cpu s':>6} lens")
    rows = []
    for seed in range(args.seeds[0], args.seeds[1] + 1):
        r = run(simulate(work, seed, args.wide), label)
        if "error" in r:
            print(f"{seed:>4} {r['error']}", flush=True)
            continue
        rows.append(r)
        print(f"{seed:>4} {r['placed']:>3}/{r['frames']:<3} {r['pairs']:5d} {r['rel']:7.2f} {r['median']:6.2f} "
              f"{r['abs']:6.2f} {r['cpu']:6.1f} {r['lens']}", flush=True)
    if rows:
        mean = {k: statistics.mean(r[k] for r in rows) for k in ("rel", "median", "abs", "cpu")}
        bad = sum(math.isfinite(r["rel"]) and r["rel"] > 2.0 for r in rows)
        print(f"mean of {len(rows)}: rel {mean['rel']:.2f} GSD, median {mean['median']:.2f} GSD, abs {mean['abs']:.2f} m, "
              f"cpu {mean['cpu']:.1f} s; {bad} above 2 GSD; {sum(r['placed'] < r['frames'] for r in rows)} with frames skipped; "
              f"{sum(r['lens'] == 'EXIF' for r in rows)} with the lens fallen back to EXIF")


if __name__ == "__main__":
    main()
