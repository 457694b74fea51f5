"""Benchmark of uavmosaic:track_flight on realistic inputs (issue 18); prints the figures, asserts nothing.

Cases (simulated with core.simulation over ../shared/data/swellendam with the SRTM DEM):
  high  fixed-wing at constant altitude, 450-1000 m above ground, >= 10 km path, barometric altitude with a bias
  low   300 m above ground, 1 km path, with buildings (for the shape fallback)
  rate  frames/s of 1280x960 frames, VO only and with reference fixes (procedural scene)

What the tracker gets is what a user has, not the simulator's truth:
  - the reference is made from another source (core.simulation.reference.independent_reference: the truth
    orthophoto 2x coarser, blurred, season/colour/contrast shift, shifted by a georeferencing error drawn per
    seed from N(0, 2 m) per axis, or --shift);
  - the XMP pitch/roll carry 1 degree of error (SimulationConfig.attitude_sigma_deg, the default);
  - the DEM that scales the odometry is the SRTM 2x coarser with an offset and noise (core.simulation.dem);
  - the start position (the GNSS fix before GPS is lost) is off the truth by an error drawn per seed from
    N(0, 2 m) per axis, the accuracy the tracker is told (KalmanConfig.start_sigma, START_ACCURACY).
Each case reports VO only, with fixes, and (where outlines exist) with fixes plus shapes, and the share of
frames whose 95 % error ellipse holds the truth (calibrated: 90-98 %), and the errors of the track and of the
fixes in the map's frame (against the truth moved by the map's shift: what the tracker adds to the map's error).

    python bench/track_flight.py --case all [--work /tmp/uavmosaic-bench] [--seeds 12,13,14] [--shift 3,-2]
"""
from __future__ import annotations

import argparse
import csv
import json
import logging
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
SHARED = REPO.parent / "shared" / "data" / "swellendam"
TILE = SHARED / "3420B_2010_328_RGB_LATLNG.tif"
DEM = SHARED / "srtm_41_19.tif"


def _import_package():
    """Make the repo importable as 'uavmosaic' (as tests/conftest.py does)."""
    folder = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-"))
    (folder / "uavmosaic").symlink_to(REPO, target_is_directory=True)
    sys.path.insert(0, str(folder))


def simulate(work: Path, name: str, **kw):
    """Simulate once; reuse the flight when it already exists."""
    from uavmosaic.core import simulation as sim

    out = work / name
    if not (out / "truth" / "poses.json").is_file():
        t = time.perf_counter()
        sim.run_simulation(sim.SimulationConfig(**kw), out)
        print(f"[{name}] simulated in {time.perf_counter() - t:.0f} s")
    return out, sim.Truth.load(out)


def write_baro_csv(flight: Path, truth, bias: float, sigma: float, seed: int = 4) -> Path:
    """Barometric altitude per frame: true altitude + constant bias + white noise."""
    rng = np.random.default_rng(seed)
    path = flight / "baro.csv"
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["frame", "altitude"])
        for i, f in enumerate(truth.frames):
            w.writerow([i + 1, f"{f.centre[2] + bias + rng.normal(0, sigma):.2f}"])
    return path


def write_plan(flight: Path, waypoints) -> Path:
    """The planned path (waypoints around the scene centre) as a line GeoPackage."""
    import geopandas as gpd
    from shapely.geometry import LineString

    doc = json.loads((flight / "truth" / "poses.json").read_text())
    ox, oy = doc["origin"]
    line = LineString([(ox + x, oy + y) for x, y in waypoints])
    path = flight / "plan.gpkg"
    gpd.GeoDataFrame({"name": ["plan"]}, geometry=[line], crs=doc["crs"]).to_file(path, driver="GPKG")
    return path


MAP_SIGMA_M = 2.0  # georeferencing error of the reference layer, one sigma per axis (TrackConfig.reference_sigma_m)


def map_shift(seed: int, fixed=None) -> tuple:
    """The reference layer's shift (east, north, m): `fixed`, else drawn for the seed from N(0, MAP_SIGMA_M) per
    axis (a 1-2 m national or satellite orthophoto is off by 1-5 m, CE90 about 4 m)."""
    if fixed is not None:
        return tuple(float(v) for v in fixed)
    return tuple(float(v) for v in np.random.default_rng([seed, 18]).normal(0.0, MAP_SIGMA_M, 2))


def start_position(flight: Path, truth, seed: int) -> dict:
    """The start the tracker is given: the first frame's true position off by an error drawn for the seed from
    N(0, KalmanConfig.start_sigma) per axis (a consumer drone's GNSS fix), as start_lat/start_lon."""
    from uavmosaic.core.geo import to_lonlat
    from uavmosaic.core.navigation.kalman import KalmanConfig

    sigma = KalmanConfig().start_sigma
    err = np.random.default_rng([seed, 181]).normal(0.0, sigma, 2)
    x, y = np.array(truth.frames[0].centre[:2]) + err
    lon, lat = to_lonlat(truth.crs, x, y)
    print(f"[{flight.name}] start given {err[0]:+.2f}, {err[1]:+.2f} m off the truth (sigma {sigma:.1f} m per axis)")
    return dict(start_lat=float(lat), start_lon=float(lon))


def honest_inputs(flight: Path, source: Path, shift_m, coarsen: float = 2.0, seed: int = 0):
    """The independent reference and the perturbed DEM of a case (written once per shift and seed, beside the
    flight)."""
    from uavmosaic.core.simulation.dem import DemError, perturbed_dem
    from uavmosaic.core.simulation.reference import ReferenceLook, independent_reference

    ref = flight / f"independent_reference_{shift_m[0]:+.2f}_{shift_m[1]:+.2f}_{seed}.tif"
    dem = flight / f"perturbed_dem_{seed}.tif"
    if not ref.is_file():
        independent_reference(str(source), str(ref), ReferenceLook(coarsen=coarsen, shift_m=shift_m, seed=1 + seed))
    if not dem.is_file():
        perturbed_dem(str(DEM), str(dem), DemError(offset_m=5.0, noise_m=4.0, coarsen=2.0, seed=2 + seed))
    return str(ref), str(dem)


def coverage(label: str, gpkg: str) -> dict:
    """Share of frames whose 95 % ellipse (filtered and smoothed covariance) holds the truth, and mean NEES."""
    import geopandas as gpd

    f = gpd.read_file(gpkg, layer="frames")
    out = {}
    if "true_x" not in f.columns or f["true_x"].isna().all():
        return out
    for kind, prefix in (("filtered", ""), ("smoothed", "smooth_")):
        e = np.stack([f[f"{prefix}x"] - f["true_x"], f[f"{prefix}y"] - f["true_y"]], axis=1)
        cov = np.stack([np.stack([f[f"{prefix}cov_xx"], f[f"{prefix}cov_xy"]], axis=1),
                        np.stack([f[f"{prefix}cov_xy"], f[f"{prefix}cov_yy"]], axis=1)], axis=1)
        nees = np.einsum("ni,nij,nj->n", e, np.linalg.inv(cov), e)
        out[kind] = float(np.mean(nees <= 5.991))
        print(f"[{label}] {kind:9s} 95 % ellipse holds the truth in {100 * out[kind]:.0f} % of frames "
              f"(mean NEES {nees.mean():.2f}, ideal 2)")
    return out


def own_error(label: str, gpkg: str, shift) -> dict:
    """The track's and the fixes' errors against the truth moved by the reference's shift (the map's frame):
    what the tracker adds to the map's own error. Fix errors are split into a smooth part (running mean over 15
    frames: shared by neighbouring frames) and the white rest (per frame)."""
    import geopandas as gpd

    f = gpd.read_file(gpkg, layer="frames")
    tx, ty = f["true_x"] + shift[0], f["true_y"] + shift[1]
    out = {}
    for kind, prefix in (("filtered", ""), ("smoothed", "smooth_")):
        out[kind] = float(np.hypot(f[f"{prefix}x"] - tx, f[f"{prefix}y"] - ty).mean())
    print(f"[{label}] in the map's frame (truth + shift): filtered {out['filtered']:.2f} m, smoothed "
          f"{out['smoothed']:.2f} m")
    for name, cols in (("resection fix", ("fix_x", "fix_y")), ("cast fix (eq. 11)", ("fix_cast_x", "fix_cast_y"))):
        if cols[0] not in f.columns:
            continue
        e = np.stack([f[cols[0]] - tx, f[cols[1]] - ty], axis=1).astype(float)
        e = e[np.isfinite(e).all(axis=1)]
        if len(e) < 15:
            continue
        smooth = np.stack([np.convolve(c, np.ones(15) / 15, mode="same") for c in e.T], axis=1)[7:-7]
        white = (e[7:-7] - smooth).std(axis=0)
        print(f"[{label}] {name:17s} {len(e)} fixes, mean {np.hypot(*e.T).mean():.2f} m off (mean {e.mean(0)[0]:+.2f}, "
              f"{e.mean(0)[1]:+.2f}; sigma {e.std(0)[0]:.2f}, {e.std(0)[1]:.2f}); smooth part sigma "
              f"{smooth.std(0)[0]:.2f}, {smooth.std(0)[1]:.2f}, white part {white[0]:.2f}, {white[1]:.2f} m")
    return out


def per_km(label: str, result, gpkg: str) -> None:
    """Growth of the error with distance (m/km: slope of a line fit of error against distance flown)."""
    import geopandas as gpd

    f = gpd.read_file(gpkg, layer="frames")
    d = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(f["true_x"]), np.diff(f["true_y"])))]) / 1000.0
    for col in ("vo_error_m", "error_m", "smooth_error_m"):
        slope = float(np.polyfit(d, f[col].to_numpy(float), 1)[0])
        print(f"[{label}] {col:14s} grows {slope:+.2f} m/km; mean {f[col].mean():.1f} m = "
              f"{100 * f[col].mean() / result.distance_m:.3f} % of {result.distance_m:.0f} m")


def reference_feature() -> str:
    """The reference keypoints a user gets by default (the same on both stacks)."""
    from uavmosaic.core.navigation.tracking import TrackConfig

    return TrackConfig.reference_feature


def run(label: str, **kw):
    from uavmosaic.core.navigation.tracking import TrackConfig, track_flight

    r = track_flight(TrackConfig(**kw))
    print(f"[{label}] {r.frames} frames, {r.distance_m:.0f} m flown, {r.fixes} fixes, {r.rate_fps:.1f} frames/s, "
          f"{r.cpu_rate_fps:.1f} frames per CPU second ({r.prepare_seconds:.1f} s preparation: inputs, reference "
          f"keypoints)")
    return r


def table(label: str, result) -> None:
    """Paper 003 Table 2 rows: accumulated, RMSE, mean, std, mean % of distance; plus max and growth."""
    heads = " ".join(f"{h:>8s}" for h in ("accum.", "RMSE", "mean", "std", "max", "mean %", "final"))
    print(f"[{label}] {'track':9s} {heads}")
    for kind, s in result.stats.items():
        print(f"[{label}] {kind:9s} {s.accumulated:8.1f} {s.rmse:8.2f} {s.mean:8.2f} {s.std:8.2f} {s.max:8.2f} "
              f"{s.mean_pct:8.2f} {s.final:8.2f}")


def growth(label: str, gpkg: str) -> None:
    """Mean error per third of the flight (no growth with distance when the last third is not worse)."""
    import geopandas as gpd

    f = gpd.read_file(gpkg, layer="frames")
    for col in ("vo_error_m", "error_m"):
        thirds = [float(np.mean(part)) for part in np.array_split(f[col].to_numpy(float), 3)]
        print(f"[{label}] {col:11s} mean per third of the path: " + ", ".join(f"{v:.1f}" for v in thirds))


def relief(flight: Path, label: str) -> None:
    """Terrain elevation range under the true path and the true height above ground."""
    from uavmosaic.core.io.raster import DemSampler
    from uavmosaic.core.simulation import Truth

    truth = Truth.load(flight)
    xyz = np.array([f.centre for f in truth.frames])
    ground = DemSampler(str(DEM), truth.crs)(xyz[:, 0], xyz[:, 1])
    print(f"[{label}] terrain under the path {ground.min():.0f}..{ground.max():.0f} m, height above ground "
          f"{(xyz[:, 2] - ground).min():.0f}..{(xyz[:, 2] - ground).max():.0f} m, {len(xyz)} frames")


def case_high(work: Path, fixed_shift=None) -> None:
    wps = ((-500.0, -2600.0), (-500.0, 2600.0), (500.0, 2600.0), (500.0, -2600.0))
    flight, truth = simulate(work, "high18", scene_raster=str(TILE), dem_raster=str(DEM), width=480, height=360,
                             hfov_deg=40.0, altitude=1000.0, waypoints=wps, frame_spacing_m=35.0, buildings=0,
                             water=False, gcp_targets=0, wobble_m=5.0, tilt_jitter_deg=1.5, seed=11)
    relief(flight, "high")
    baro = write_baro_csv(flight, truth, bias=25.0, sigma=3.0)
    plan = write_plan(flight, wps)
    shift = map_shift(11, fixed_shift)
    print(f"[high] reference shifted by ({shift[0]:+.2f}, {shift[1]:+.2f}) m = {np.hypot(*shift):.2f} m")
    reference, dem = honest_inputs(flight, flight / "truth" / "orthophoto.tif", shift)
    common = dict(images_dir=str(flight / "images"), camera_file=str(flight / "truth" / "camera.json"),
                  altitude_csv=str(baro), dem=dem, truth_file=str(flight / "truth" / "poses.json"),
                  **start_position(flight, truth, 11))
    vo = run("high VO only", output=str(work / "high_vo.gpkg"), **common)
    ref = run("high with fixes", output=str(work / "high_ref.gpkg"), reference=reference,
              reference_feature=reference_feature(), keypoint_budget=5000, flight_plan=str(plan),
              cache_dir=str(work), **common)
    table("high VO only", vo)
    table("high with fixes", ref)
    print("[high] with fixes + shapes: n/a (no buildings under a 1000 m route)")
    growth("high", ref.output)
    per_km("high", ref, ref.output)
    coverage("high", ref.output)
    own_error("high", ref.output, shift)


def case_low(work: Path, seeds, shift=None) -> None:
    """The low route for each seed (flight, reference look, DEM error and map shift drawn per seed), then the
    mean over the seeds."""
    rows = []
    for seed in seeds:
        rows.append(low_seed(work, seed, shift))
    if len(rows) > 1:
        keys = rows[0].keys()
        print("[low] over seeds " + ", ".join(str(s) for s in seeds) + ": " +
              ", ".join(f"{k} {np.mean([r[k] for r in rows]):.2f}" for k in keys))


def low_seed(work: Path, seed: int, fixed_shift=None) -> dict:
    wps = ((-250.0, -250.0), (250.0, -250.0), (250.0, 250.0))
    name = "low18" if seed == 12 else f"low18-s{seed}"
    flight, truth = simulate(work, name, scene_raster=str(TILE), dem_raster=str(DEM), width=640, height=480,
                             altitude=300.0, waypoints=wps, frame_spacing_m=10.0, buildings=40, water=False,
                             gcp_targets=0, tilt_jitter_deg=1.0, seed=seed)
    label = f"low s{seed}"
    relief(flight, label)
    shift = map_shift(seed, fixed_shift)
    print(f"[{label}] reference shifted by ({shift[0]:+.2f}, {shift[1]:+.2f}) m = {np.hypot(*shift):.2f} m")
    reference, dem = honest_inputs(flight, flight / "truth" / "orthophoto.tif", shift, seed=seed - 12)
    common = dict(images_dir=str(flight / "images"), camera_file=str(flight / "truth" / "camera.json"),
                  dem=dem, truth_file=str(flight / "truth" / "poses.json"), **start_position(flight, truth, seed))
    vo = run(f"{label} VO only", output=str(work / f"{name}_vo.gpkg"), **common)
    ref = run(f"{label} with fixes", output=str(work / f"{name}_ref.gpkg"), reference=reference,
              reference_feature=reference_feature(), cache_dir=str(work), **common)
    table(f"{label} VO only", vo)
    table(f"{label} with fixes", ref)
    if seed == 12:
        shapes = run(f"{label} with fixes + shapes", output=str(work / f"{name}_shapes.gpkg"), reference=reference,
                     reference_feature=reference_feature(), cache_dir=str(work), use_shapes=True,
                     outlines=str(flight / "truth" / "buildings.gpkg"), **common)
        table(f"{label} with fixes + shapes", shapes)
    per_km(label, ref, ref.output)
    cov = coverage(label, ref.output)
    own = own_error(label, ref.output, shift)
    return {"shift": float(np.hypot(*shift)), "filtered": ref.stats["filtered"].mean,
            "smoothed": ref.stats["smoothed"].mean, "own filtered": own["filtered"], "own smoothed": own["smoothed"],
            "ellipse filtered": cov.get("filtered", np.nan), "ellipse smoothed": cov.get("smoothed", np.nan)}


def case_rate(work: Path) -> None:
    import cv2

    cv2.setNumThreads(1)  # the target is one core
    flight, _ = simulate(work, "rate", width=1280, height=960, altitude=100.0, lines=1, frames_per_line=40,
                         forward_overlap=0.8, buildings=10, water=False, gcp_targets=0, seed=13)
    common = dict(images_dir=str(flight / "images"), camera_file=str(flight / "truth" / "camera.json"),
                  truth_file=str(flight / "truth" / "poses.json"))
    run("rate 1280x960 VO only", output=str(work / "rate_vo.gpkg"), **common)
    run("rate 1280x960 VO only (2nd run, warm cache)", output=str(work / "rate_vo.gpkg"), **common)
    ref = run("rate 1280x960 with fixes every frame", output=str(work / "rate_ref.gpkg"),
        reference=str(flight / "truth" / "orthophoto.tif"), reference_feature=reference_feature(),
        cache_dir=str(work), **common)
    ref3 = run("rate 1280x960 with fixes every 3rd frame", output=str(work / "rate_ref3.gpkg"),
               reference=str(flight / "truth" / "orthophoto.tif"), reference_feature=reference_feature(),
               cache_dir=str(work), fix_every=3, register_every=0, **common)
    table("rate fixes every frame", ref)
    table("rate fixes every 3rd frame", ref3)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", choices=("high", "low", "rate", "all"), default="all")
    parser.add_argument("--work", default=str(Path(tempfile.gettempdir()) / "uavmosaic-bench-tracking"))
    parser.add_argument("--seeds", default="12", help="low route: comma-separated flight seeds (12 = the default)")
    parser.add_argument("--shift", default=None, help="reference shift 'east,north' in metres (default: drawn per "
                        "seed from N(0, 2 m) per axis)")
    parser.add_argument("--verbose", action="store_true")
    args = parser.parse_args()
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(name)s: %(message)s")
    _import_package()
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    if args.case in ("high", "low") and not SHARED.is_dir():
        sys.exit(f"{SHARED} is absent: the high/low cases need the shared swellendam data")
    shift = tuple(float(v) for v in args.shift.split(",")) if args.shift else None
    seeds = [int(v) for v in args.seeds.split(",")]
    cases = {"high": lambda: case_high(work, shift), "low": lambda: case_low(work, seeds, shift),
             "rate": lambda: case_rate(work)}
    for name in (("rate", "low", "high") if args.case == "all" else (args.case,)):
        cases[name]()


if __name__ == "__main__":
    main()
