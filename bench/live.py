"""Live mosaic figures: latency of one photo into the preview, sustained photos/s, memory over a long run.

    python bench/live.py                      # 2 x 12 frames of 1600x1200 at 0.6 MP, SIFT and ORB
    python bench/live.py --memory 300         # only RSS over a 300-photo run of a 10 x 30 simulated flight

Latency is one photo through receive + read_photo + register (features, reduced copy, matching,
placement, preview tile and footprints) on one thread, with its CPU time, the two halves, and the
feature extraction alone beside it (same run: the ratio is what survives a busy machine). Sustained rate:
run_live on a folder filled at once (watcher included), photos over the time from start to the last
preview update. The memory run feeds distinct photos of a longer simulated flight (`--memory-flight`,
10 lines x 30 by default: ~10 min to simulate once, then cached). Re-feeding the same 24 photos is not
fair: every copy lies under every earlier copy, so each tile draws them all and each copy matches its
twins with every keypoint an inlier.
Prints figures; asserts nothing. Timings on a shared machine are noisy: compare figures of one run.
"""
from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _import_package():
    link_dir = Path(tempfile.mkdtemp(prefix="uavmosaic-bench-live-"))
    (link_dir / "uavmosaic").symlink_to(ROOT, target_is_directory=True)
    sys.path.insert(0, str(link_dir))


def _rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def _flight(cache: Path, lines: int, per_line: int) -> Path:
    from uavmosaic.core import simulation as sim

    folder = cache / f"flight_{lines}x{per_line}"
    if not (folder / "images").is_dir():
        sim.run_simulation(sim.SimulationConfig(lines=lines, frames_per_line=per_line, buildings=20, seed=3,
                                                water=False, terrain_relief_m=0.0), folder)
    return folder / "images"


def _pct(values, q) -> float:
    import numpy as np

    return float(np.percentile(values, q)) if values else float("nan")


def latency(images: Path, method: str, out: Path) -> None:
    from uavmosaic.core.mosaic import live
    from uavmosaic.core.mosaic.config import MosaicConfig
    from uavmosaic.core.mosaic.features import extract

    cfg = MosaicConfig(images=str(images), output=str(out / f"{method}.tif"), method=method, workers=1)
    lcfg = live.LiveConfig(cfg, refine_every=10)
    state = live.LiveState()
    total, cpu, read, reg, feat = [], [], [], [], []
    for p in sorted(images.iterdir()):
        t, c = time.perf_counter(), time.process_time()
        frame = live.receive(lcfg, state, p)
        got = live.read_photo(lcfg, state.camera, frame)
        t1 = time.perf_counter()
        live.register(lcfg, state, frame.index, *got)
        t2 = time.perf_counter()
        total.append(t2 - t)
        cpu.append(time.process_time() - c)
        read.append(t1 - t)
        reg.append(t2 - t1)
        t = time.perf_counter()
        extract(str(p), state.camera, method, cfg.megapixels, cfg.max_keypoints)
        feat.append(time.perf_counter() - t)
    live.remove_reduced(lcfg.preview_path)
    steady = slice(3, None)  # after the seed
    print(f"{method}: {len(total)} photos, placed {len(state.ground)}, refinements {state.refinements}; "
          f"per photo into the preview median {_pct(total[steady], 50):.3f} s, p90 {_pct(total[steady], 90):.3f} s, "
          f"max {max(total[steady]):.3f} s, CPU median {_pct(cpu[steady], 50):.3f} s "
          f"(read: features + reduced copy {_pct(read[steady], 50):.3f} s, register: match + place + tile + "
          f"footprints {_pct(reg[steady], 50):.3f} s); features alone median {_pct(feat, 50):.3f} s "
          f"(ratio preview/features {_pct(total[steady], 50) / _pct(feat, 50):.2f})")


def sustained(images: Path, method: str, out: Path) -> None:
    from uavmosaic.core.mosaic import live
    from uavmosaic.core.mosaic.config import MosaicConfig

    inbox = out / f"inbox_{method}"
    shutil.rmtree(inbox, ignore_errors=True)
    shutil.copytree(images, inbox)
    cfg = MosaicConfig(images=str(inbox), output=str(out / f"sustained_{method}.tif"), method=method, workers=2)
    stamps = []
    t0 = time.perf_counter()
    res = live.run_live(live.LiveConfig(cfg, idle_timeout_s=1.0, stable_s=0.05, poll_s=0.05),
                        on_update=lambda s: stamps.append(time.perf_counter()))
    t_end = time.perf_counter()
    n = len(stamps)
    print(f"{method}: sustained {n / (stamps[-1] - t0):.2f} photos/s over {n} photos (watcher + preview, "
          f"{cfg.workers} reading threads); "
          f"final batch stages {t_end - stamps[-1] - 1.0:.1f} s; placed {res.mosaic.placed}, skipped {res.mosaic.skipped}")


def paced(images: Path, method: str, out: Path, rate: float) -> None:
    """Photos delivered at `rate` per second by a thread (written as .part, renamed): does the preview
    keep up, and how long from a photo's arrival to its tile (queueing included)."""
    import threading

    from uavmosaic.core.mosaic import live
    from uavmosaic.core.mosaic.config import MosaicConfig

    inbox = out / f"paced_{method}"
    shutil.rmtree(inbox, ignore_errors=True)
    inbox.mkdir()
    photos = sorted(images.iterdir())
    sent = []

    def feed() -> None:
        for p in photos:
            part = inbox / (p.name + ".part")
            shutil.copyfile(p, part)
            part.rename(inbox / p.name)
            sent.append(time.perf_counter())
            time.sleep(1.0 / rate)

    cfg = MosaicConfig(images=str(inbox), output=str(out / f"paced_{method}.tif"), method=method, workers=2)
    stamps = []
    thread = threading.Thread(target=feed, daemon=True)
    thread.start()
    res = live.run_live(live.LiveConfig(cfg, idle_timeout_s=1.0, stable_s=0.05, poll_s=0.05),
                        on_update=lambda s: stamps.append(time.perf_counter()))
    thread.join()
    lat = res.latencies
    print(f"{method}: fed at {rate:g} photos/s: {len(stamps)} photos into the preview at "
          f"{(len(stamps) - 1) / (stamps[-1] - sent[0]):.2f} photos/s; arrival -> tile median {_pct(lat, 50):.2f} s, "
          f"p90 {_pct(lat, 90):.2f} s, last {lat[-1]:.2f} s (stable time 0.05 s included)")


def _held_mb(state) -> str:
    """What the live state holds in arrays: features in memory, point pairs of the pairs."""
    def nb(a) -> int:
        return 0 if a is None else a.nbytes

    feats = sum(nb(f.points) + nb(f.descriptors) + nb(f.thumbnail) for f in state.feats if f is not None)
    pairs = sum(nb(p.src) + nb(p.dst) + nb(p.disparity_at) + nb(p.disparity) for p in state.pairs)
    return (f"features {feats / 1e6:.1f} MB ({len(state.spilled)} spilled), {len(state.pairs)} pairs "
            f"{pairs / 1e6:.1f} MB")


def _refine_s(state) -> float:
    return state.refine_s[-1] if state.refine_s else float("nan")


def memory(images: Path, count: int, method: str, out: Path) -> None:
    from uavmosaic.core.mosaic import live
    from uavmosaic.core.mosaic.config import MosaicConfig

    photos = sorted(images.iterdir())[:count]
    cfg = MosaicConfig(images=str(images), output=str(out / "memory.tif"), method=method, workers=1)
    lcfg = live.LiveConfig(cfg, refine_every=10)
    state = live.LiveState()
    rss, took, refine = [], [], []
    for i, p in enumerate(photos):
        t, n = time.perf_counter(), state.refinements
        live.add_photo(lcfg, state, p)
        took.append(time.perf_counter() - t)
        if state.refinements > n:
            refine.append(took[-1])
        rss.append(_rss_mb())
        if (i + 1) in (20, 50, 150, 300) or (i + 1) % 100 == 0:
            print(f"  {i + 1} photos: RSS {rss[-1]:.0f} MB; {_held_mb(state)}; placed {len(state.ground)}; "
                  f"photo median {_pct(took[-20:], 50):.2f} s, last refining photo "
                  f"{refine[-1] if refine else float('nan'):.2f} s (refinement {_refine_s(state):.2f} s)", flush=True)
    live.remove_reduced(lcfg.preview_path)
    n = len(photos)
    print(f"memory over {n} distinct photos ({method}): RSS after 50 {rss[min(49, n - 1)]:.0f} MB, "
          f"after {n} {rss[-1]:.0f} MB, growth {(rss[-1] - rss[min(49, n - 1)]) / max(1, n - 50):.2f} MB/photo")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lines", type=int, default=2)
    ap.add_argument("--per-line", type=int, default=12)
    ap.add_argument("--methods", nargs="+", default=["sift", "orb"])
    ap.add_argument("--rate", type=float, default=3.0, help="photos/s of the paced feed (0: none)")
    ap.add_argument("--memory", type=int, default=0, help="photos of the memory run (0: none)")
    ap.add_argument("--memory-flight", default="10x30", help="LINESxPER_LINE of the memory run's flight")
    ap.add_argument("--cache", default=str(Path(tempfile.gettempdir()) / "uavmosaic-bench-live"))
    args = ap.parse_args()
    _import_package()
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    images = _flight(cache, args.lines, args.per_line)
    out = Path(tempfile.mkdtemp(prefix="live-out-", dir=cache))
    for method in args.methods if not args.memory else []:
        latency(images, method, out)
        sustained(images, method, out)
        if args.rate:
            paced(images, method, out, args.rate)
    if args.memory:
        lines, per_line = (int(v) for v in args.memory_flight.lower().split("x"))
        memory(_flight(cache, lines, per_line), args.memory, args.methods[-1], out)
    shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main()
