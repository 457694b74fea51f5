"""Speed, memory and accuracy of build_orthomosaic against OpenCV's stitcher (SCANS mode), same run.

    python bench/orthomosaic.py                 # 42 frames of 1600x1200, ours vs cv2.Stitcher
    python bench/orthomosaic.py --frames 40 --qgis   # also end to end through qgis_process.bin
    python bench/orthomosaic.py --no-camera     # as a user without a camera file: EXIF camera, self-calibrated
    python bench/orthomosaic.py --scale 100 300 1000 # time and peak memory as the survey grows (640x480, 10 lines)
    python bench/orthomosaic.py --parallax      # dense tall buildings: disparity stage on vs off

Prints figures; asserts nothing. Each measured run is a child process so peak RSS is its own.
"""
from __future__ import annotations

import argparse
import functools
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@functools.lru_cache(maxsize=None)
def _package_path() -> str:
    """A fresh folder holding `uavmosaic` -> this checkout (a shared one could point at another)."""
    link_dir = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-pkg-"))
    (link_dir / "uavmosaic").symlink_to(ROOT, target_is_directory=True)
    return str(link_dir)


def _child(code: str, *args: str) -> dict:
    """Run `code` in a fresh interpreter; returns its JSON plus wall time and peak RSS (MB)."""
    env = {**os.environ, "PYTHONPATH": _package_path()}
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t
    if out.returncode != 0:
        tail = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit code {out.returncode}"
        return {"error": tail, "wall_s": wall}
    res = json.loads(out.stdout.strip().splitlines()[-1])
    res["wall_s"] = wall
    return res


QGIS_PROCESS = "/usr/bin/qgis_process.bin"

SIMULATE = """
import json, sys
from uavmosaic.core.simulation import SimulationConfig, run_simulation
lines, per_line, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
kw = json.loads(sys.argv[4]) if len(sys.argv) > 4 else {}
r = run_simulation(SimulationConfig(lines=lines, frames_per_line=per_line, water=False, **kw), out)
print(json.dumps({"frames": r.frames}))
"""

OURS = """
import json, resource, sys, time
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.simulation.evaluate import evaluate_mosaic
flight, out, images = sys.argv[1], sys.argv[2], sys.argv[3]
kw = {"camera_file": flight + "/truth/camera.json", **(json.loads(sys.argv[4]) if len(sys.argv) > 4 else {})}
t = time.perf_counter()
r = build_orthomosaic(MosaicConfig(images=images, output=out, **kw))
dt = time.perf_counter() - t
use = resource.getrusage(resource.RUSAGE_SELF)
peak, cpu = use.ru_maxrss / 1024, use.ru_utime + use.ru_stime  # before the evaluation's own arrays and CPU
acc = evaluate_mosaic(r.report, flight)
print(json.dumps({"seconds": dt, "cpu_s": cpu, "placed": r.placed, "timings": r.timings,
                  "peak_mb": peak, "relative_gsd": acc.relative_rmse_gsd, "absolute_m": acc.absolute_rmse_m,
                  "gps_only_m": acc.gps_only_rmse_m}))
"""

STITCHER = """
import json, resource, sys, time, glob
import cv2
files = sorted(glob.glob(sys.argv[1] + "/*.jpg"))
t = time.perf_counter()
imgs = [cv2.imread(f) for f in files]
st = cv2.Stitcher_create(cv2.Stitcher_SCANS)
status, pano = st.stitch(imgs)
dt = time.perf_counter() - t
use = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({"seconds": dt, "status": int(status), "frames": len(files), "cpu_s": use.ru_utime + use.ru_stime,
                  "peak_mb": use.ru_maxrss / 1024}))
"""


def flight(cache: Path, lines: int, per_line: int, name: str = "", **scene) -> Path:
    d = cache / f"flight_{lines}x{per_line}{name}"
    if not (d / "truth" / "poses.json").is_file():
        r = _child(SIMULATE, str(lines), str(per_line), str(d), json.dumps(scene))
        if "error" in r:
            sys.exit(f"simulation failed: {r['error']}")
    return d


def _children_cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def through_qgis(flight_dir: Path, images: Path, repeats: int, camera: bool = True) -> list:
    """(wall, CPU) seconds of `qgis_process run uavmosaic:build_orthomosaic` (startup included), `repeats` times;
    with the flight's camera file, or (`camera` False) none, as a user without one."""
    work = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-qgis-"))
    (work / "runtime").mkdir(mode=0o700)
    env = {**os.environ, "QGIS_PLUGINPATH": _package_path(), "QGIS_CUSTOM_CONFIG_PATH": str(work / "profile"),
           "XDG_RUNTIME_DIR": str(work / "runtime"), "QT_QPA_PLATFORM": "offscreen", "PYTHONNOUSERSITE": "1"}
    subprocess.run([QGIS_PROCESS, "plugins", "enable", "uavmosaic"], env=env, check=True, capture_output=True)
    times = []
    for k in range(repeats):
        t, c = time.perf_counter(), _children_cpu()
        cam = [f"CAMERA={flight_dir / 'truth' / 'camera.json'}"] if camera else []
        done = subprocess.run([QGIS_PROCESS, "run", "uavmosaic:build_orthomosaic", "--", f"INPUT={images}", *cam,
                               f"OUTPUT={work / f'q{k}.tif'}"], env=env, capture_output=True, text=True)
        times.append((time.perf_counter() - t, _children_cpu() - c) if done.returncode == 0 else (float("nan"),) * 2)
        if done.returncode != 0:
            print("qgis_process failed: " + (done.stderr.strip().splitlines() or ["?"])[-1])
    return times


def scale(cache: Path, counts: list, size: tuple) -> None:
    """Time and peak memory from the smallest to the largest survey: 10 lines of n / 10 photos of `size`."""
    print(f"scale: 10 lines, photos {size[0]}x{size[1]}, no water; each run a fresh process")
    print(f"{'frames':>7} {'seconds':>8} {'frames/s':>9} {'s/frame':>8} {'x first':>8} {'CPU s/frame':>11} "
          f"{'peak MB':>8}  stages (s)")
    first = None
    for n in counts:
        d = flight(cache, 10, max(1, n // 10), f"_{size[0]}x{size[1]}", width=size[0], height=size[1])
        r = _child(OURS, str(d), str(d / "bench.tif"), str(d / "images"))
        if "error" in r:
            print(f"{n:>7} failed: {r['error']}")
            continue
        per = r["seconds"] / r["placed"]
        first = first or per
        stages = ", ".join(f"{k} {v:.1f}" for k, v in r["timings"].items())
        print(f"{r['placed']:>7} {r['seconds']:>8.1f} {1 / per:>9.2f} {per:>8.3f} {per / first:>8.2f} "
              f"{r['cpu_s'] / r['placed']:>11.3f} {r['peak_mb']:>8.0f}  {stages}", flush=True)


def parallax(cache: Path) -> None:
    """Disparity stage (parallax-aware verification + filter) on vs off, same frames, same run."""
    print(f"{'seed':>4} {'disparity':>9} {'refinement':>10} {'placed':>6} {'relative GSD':>12} {'absolute m':>10}")
    for seed in (1, 2, 3):
        d = flight(cache, 3, 14, f"_town{seed}", seed=seed, width=960, height=720, buildings=300,
                   building_max_height_m=24.0, terrain_relief_m=0.0)
        for refine in (True, False):
            for disp in (None, 0.0):
                r = _child(OURS, str(d), str(d / "bench.tif"), str(d / "images"),
                           json.dumps({"disparity_px": disp, "global_refinement": refine}))
                if "error" in r:
                    print(f"{seed:>4} failed: {r['error']}")
                    continue
                print(f"{seed:>4} {'on' if disp is None else 'off':>9} {'on' if refine else 'off':>10} {r['placed']:>6} "
                      f"{r['relative_gsd']:>12.2f} {r['absolute_m']:>10.2f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cache", default=str(Path(tempfile.gettempdir()) / "uavmosaic-bench"))
    ap.add_argument("--scale", nargs="*", type=int, help="frame counts for the growth table")
    ap.add_argument("--scale-size", default="640x480", help="photo size of the scale flights (WxH)")
    ap.add_argument("--qgis", type=int, default=0, metavar="N",
                    help="also run N times end to end through qgis_process.bin (startup included)")
    ap.add_argument("--no-stitcher", action="store_true")
    ap.add_argument("--parallax", action="store_true",
                    help="flat town of 300 buildings up to 24 m (30%% of the 80 m flying height), seeds 1-3")
    ap.add_argument("--frames", type=int, default=42, help="first N frames of the 3x14 flight (both tools)")
    ap.add_argument("--no-camera", action="store_true",
                    help="no camera file (EXIF camera, self-calibrated, as a user without one) instead of the flight's")
    a = ap.parse_args()
    cache = Path(a.cache)
    cache.mkdir(parents=True, exist_ok=True)
    print(f"machine: {os.cpu_count()} cores; python {sys.version.split()[0]}")
    if a.parallax:
        parallax(cache)
        return
    if a.scale:
        scale(cache, a.scale, tuple(int(v) for v in a.scale_size.lower().split("x")))
        return
    d = flight(cache, 3, 14)
    subset = cache / f"subset_{a.frames}"
    subset.mkdir(exist_ok=True)
    for p in sorted((d / "images").glob("*.jpg"))[:a.frames]:
        if not (subset / p.name).exists():
            (subset / p.name).symlink_to(p)
    ours = _child(OURS, str(d), str(d / "bench.tif"), str(subset), json.dumps({"camera_file": None} if a.no_camera else {}))
    if "error" in ours:
        sys.exit(f"build_orthomosaic failed: {ours['error']}")
    fps = ours["placed"] / ours["seconds"]
    print(f"build_orthomosaic: {ours['placed']} frames 1600x1200 in {ours['seconds']:.1f} s = {fps:.2f} frames/s, "
          f"CPU {ours['cpu_s']:.1f} s, peak {ours['peak_mb']:.0f} MB")
    print("  camera: " + ("none (EXIF, self-calibrated)" if a.no_camera else "the flight's camera file"))
    print("  stages (s): " + ", ".join(f"{k} {v:.1f}" for k, v in ours["timings"].items()))
    print(f"  accuracy: relative {ours['relative_gsd']:.2f} GSD, absolute {ours['absolute_m']:.2f} m "
          f"(GPS only {ours['gps_only_m']:.2f} m)")
    qgis = through_qgis(d, subset, a.qgis, not a.no_camera) if a.qgis else []
    for k, (q, cpu) in enumerate(qgis):
        print(f"qgis_process run {k + 1}: {a.frames} frames in {q:.1f} s = {a.frames / q:.2f} photos/s, CPU {cpu:.1f} s "
              "(startup included)")
    if a.no_stitcher:
        return
    st = _child(STITCHER, str(subset))
    if "error" in st:
        print(f"cv2.Stitcher (SCANS): failed: {st['error']}")
        return
    sfps = st["frames"] / st["seconds"]
    ok = "ok" if st["status"] == 0 else f"status {st['status']} (no panorama)"
    print(f"cv2.Stitcher (SCANS): {st['frames']} frames in {st['seconds']:.1f} s = {sfps:.2f} frames/s, "
          f"CPU {st['cpu_s']:.1f} s, peak {st['peak_mb']:.0f} MB, {ok}")
    print(f"throughput ratio ours / stitcher: {fps / sfps:.2f}x (CPU {st['cpu_s']:.1f} s against {ours['cpu_s']:.1f} s: "
          f"{st['cpu_s'] / ours['cpu_s']:.2f}x)")
    if qgis:
        best = min(q for q, _ in qgis)
        print(f"throughput ratio qgis_process (best of {len(qgis)}) / stitcher: {st['seconds'] / best:.2f}x")


if __name__ == "__main__":
    main()
