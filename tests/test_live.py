"""Live mosaic (issue 15): simulator photos fed into a folder from a thread, as a downlink delivers them."""
from __future__ import annotations

import shutil
import threading
import time
from pathlib import Path
from typing import Any, Dict, List

import pytest
import rasterio

from uavmosaic.core import simulation as sim
from uavmosaic.core.georef.quality import raster_accuracy
from uavmosaic.core.io.watch import FolderWatcher
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.live import LiveConfig, run_live
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.simulation.jpeg import drop_xmp

FLIGHT = dict(width=480, height=360, lines=2, frames_per_line=8, buildings=8, seed=7, water=False,
              terrain_relief_m=0.0)
IDLE = 2.0
EARLY = 7  # index of the photo delivered first: no neighbour has arrived yet, so it waits
BROKEN = "frame_0099.jpg"
DUPLICATE = "frame_0003_copy.jpg"


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**FLIGHT), tmp_path_factory.mktemp("live_flight"))


def _photos(flight) -> List[Path]:
    return sorted(Path(flight.images_dir).iterdir())


def _deliver(src: Path, folder: Path, name: str) -> None:
    """As a downlink does: written under a temporary name, renamed when complete."""
    part = folder / (name + ".part")
    shutil.copyfile(src, part)
    part.rename(folder / name)


def feeder(flight, folder: Path, preview: Path, interval: float, seen: Dict[str, Any]) -> threading.Thread:
    """A thread delivering the photos at `interval`: one photo early (out of order), a duplicate, an
    undecodable photo and a non-photo; before the last photo it records what the preview holds."""
    photos = _photos(flight)
    order = [photos[EARLY]] + [p for i, p in enumerate(photos) if i != EARLY]

    def run() -> None:
        for n, p in enumerate(order):
            if n == len(order) - 1:
                seen["preview_before_last"] = _preview_state(preview)
            _deliver(p, folder, p.name)
            if n == 6:
                (folder / BROKEN).write_bytes(photos[4].read_bytes()[:2000] + b"\0" * 5000)
                (folder / "notes.txt").write_text("flight log")
                _deliver(photos[3], folder, DUPLICATE)
            time.sleep(interval)
        seen["last_delivery"] = time.monotonic()

    return threading.Thread(target=run, daemon=True)


def _preview_state(preview: Path) -> Dict[str, Any]:
    if not preview.is_file():
        return {"exists": False}
    with rasterio.open(preview) as src:
        alpha = src.read(4)
        return {"exists": True, "crs": src.crs, "covered": float((alpha > 0).mean())}


@pytest.fixture(scope="module")
def live_run(flight, tmp_path_factory):
    inbox = tmp_path_factory.mktemp("live_inbox")
    out = tmp_path_factory.mktemp("live_out")
    cfg = MosaicConfig(images=str(inbox), output=str(out / "live.tif"), camera_file=flight.camera_json,
                       footprints=str(out / "live_footprints.gpkg"), workers=1)
    lcfg = LiveConfig(cfg, idle_timeout_s=IDLE, refine_every=4, stable_s=0.2, poll_s=0.1)
    seen: Dict[str, Any] = {}
    statuses = []
    thread = feeder(flight, inbox, lcfg.preview_path, 0.3, seen)
    thread.start()
    result = run_live(lcfg, on_update=statuses.append)
    seen["returned"] = time.monotonic()
    thread.join(5)
    return result, seen, statuses, lcfg


@pytest.fixture(scope="module")
def batch(flight, tmp_path_factory):
    """build_orthomosaic on the photos the live run received (the duplicate was left out by it)."""
    folder = tmp_path_factory.mktemp("batch_photos")
    photos = _photos(flight)
    for p in photos:
        shutil.copyfile(p, folder / p.name)
    (folder / BROKEN).write_bytes(photos[4].read_bytes()[:2000] + b"\0" * 5000)
    out = tmp_path_factory.mktemp("batch_out")
    return build_orthomosaic(MosaicConfig(images=str(folder), output=str(out / "batch.tif"),
                                          camera_file=flight.camera_json, footprints=str(out / "fp.gpkg"), workers=1))


def test_preview_is_georeferenced_before_the_last_photo(live_run, flight):
    _, seen, statuses, lcfg = live_run
    state = seen["preview_before_last"]
    assert state["exists"] and state["crs"] is not None and state["crs"].to_epsg() == int(flight.crs.split(":")[1])
    assert state["covered"] > 0.3
    assert lcfg.preview_footprints.is_file()
    assert statuses[-1].placed == flight.frames and statuses[-1].waiting == 0


def test_run_ends_by_itself_after_the_idle_timeout(live_run):
    result, seen, _, _ = live_run
    assert "last_delivery" in seen
    assert seen["returned"] - seen["last_delivery"] >= IDLE - 0.5  # waited for IDLE (minus the feed interval)
    assert result.refinements >= 2


def test_downlink_faults_are_logged_and_reported(live_run, flight):
    import json

    result, _, _, _ = live_run
    ignored = dict(result.ignored)
    assert ignored["notes.txt"].startswith("not a photo")
    assert ignored[DUPLICATE] == "duplicate of frame_0004.jpg (same size and content)"
    assert not any(name.endswith(".part") for name in ignored)
    assert _photos(flight)[EARLY].name in result.waited  # no neighbour when it came: placed when they did
    live = json.loads(Path(result.mosaic.report).read_text())["live"]
    assert {f["file"] for f in live["ignored_files"]} == {"notes.txt", DUPLICATE}
    assert len(result.received) == flight.frames + 1 and BROKEN in result.received


def test_final_mosaic_matches_the_batch_mosaic(live_run, batch, flight):
    import geopandas as gpd

    result, _, _, _ = live_run
    final = result.mosaic
    assert (final.placed, final.skipped) == (batch.placed, batch.skipped) == (flight.frames, 1)
    live_fp, batch_fp = gpd.read_file(final.footprints), gpd.read_file(batch.footprints)
    assert dict(zip(live_fp.file, live_fp.reason)) == dict(zip(batch_fp.file, batch_fp.reason))
    assert "cannot be decoded" in dict(zip(live_fp.file, live_fp.reason))[BROKEN]
    acc = raster_accuracy(final.output, batch.output)
    assert acc.windows >= 10 and acc.relative_rmse_gsd <= 0.5, acc
    with rasterio.open(final.output) as src:
        assert src.crs is not None and src.count == 4


def test_watcher_waits_for_a_stable_size(tmp_path):
    w = FolderWatcher(tmp_path, stable_s=1.0)
    (tmp_path / "a.jpg").write_bytes(b"x" * 10)
    (tmp_path / "b.jpg.part").write_bytes(b"x" * 10)
    (tmp_path / ".hidden.jpg").write_bytes(b"x" * 10)
    assert w.poll(0.0).photos == []
    (tmp_path / "a.jpg").write_bytes(b"x" * 20)  # still growing
    assert w.poll(0.9).photos == []
    assert w.poll(1.5).photos == []
    assert [p.name for p in w.poll(2.0).photos] == ["a.jpg"]
    assert w.poll(5.0).photos == [] and w.pending == 0


@pytest.mark.qgis
def test_qgis_process_live_mosaic_with_a_feeder(qgis_process: Any, flight, tmp_path: Path):
    inbox = tmp_path / "inbox"
    inbox.mkdir()
    photos = _photos(flight)

    def feed() -> None:
        time.sleep(3.0)  # qgis_process is starting
        for p in photos:
            _deliver(p, inbox, p.name)
            time.sleep(0.2)

    thread = threading.Thread(target=feed, daemon=True)
    thread.start()
    out = tmp_path / "mosaic.tif"
    answer = qgis_process("uavmosaic:live_mosaic", INPUT=str(inbox), OUTPUT=str(out), IDLE_TIMEOUT=8,
                          CAMERA=flight.camera_json, REFINE_EVERY=5)
    thread.join(5)
    res = answer["results"]
    assert res["PLACED"] == flight.frames and res["SKIPPED"] == 0
    with rasterio.open(res["OUTPUT"]) as src:
        assert src.crs is not None
    with rasterio.open(res["PREVIEW"]) as src:
        assert src.crs is not None and (src.read(4) > 0).mean() > 0.3
    assert Path(res["FOOTPRINTS"]).is_file() and Path(res["REPORT"]).is_file()


def test_preview_from_reduced_copies_matches_the_truth(live_run, flight):
    """The preview tiles are sampled from reduced copies through the scaled camera: on the simulator's
    orthophoto they sit within a preview pixel (a wrong scale or half-pixel shift would show here)."""
    _, _, _, lcfg = live_run
    acc = raster_accuracy(str(lcfg.preview_path), flight.orthophoto, window=24)
    assert acc.windows >= 20, acc
    assert acc.relative_rmse_m <= 1.0 * acc.gsd_m and acc.absolute_rmse_m <= 1.5 * acc.gsd_m, acc
    assert not (lcfg.preview_path.with_name(lcfg.preview_path.stem + "_tiles") / "reduced").exists()


def _live_centres(flight, out: Path, window: int):
    """Frame centres (CRS metres) after add_photo over the flight, refining every 3 frames over a
    window of `window` frames; with the state (spilled features, light pairs)."""
    from uavmosaic.core.mosaic import live

    cfg = MosaicConfig(images=flight.images_dir, output=str(out / f"w{window}.tif"), camera_file=flight.camera_json,
                       workers=1)
    lcfg = LiveConfig(cfg, refine_every=3, refine_window=window)
    state = live.LiveState()
    for p in _photos(flight):
        live.add_photo(lcfg, state, p)
    cam = state.camera
    centres = {k: (W @ [cam.cx, cam.cy, 1.0])[:2] for k, W in state.shifted().items()}
    return centres, state, lcfg


def test_windowed_refinement_and_spilled_features_keep_the_placement(flight, tmp_path: Path):
    """Features of frames out of the recent window live in .npz files (read back for the other line's
    GPS-near matches), and a refinement re-solves only a window of frames: the frames stay as close to
    the simulator's camera centres as with refinements over all frames (within half a GSD, RMS)."""
    import json

    import numpy as np

    from uavmosaic.core.mosaic import live

    truth = {f["index"]: np.array(f["centre"][:2]) for f in json.loads(Path(flight.poses_json).read_text())["frames"]}
    full, _, _ = _live_centres(flight, tmp_path, 100)
    windowed, state, lcfg = _live_centres(flight, tmp_path, 5)
    assert set(windowed) == set(full) and len(full) == flight.frames

    def rms(centres) -> float:
        return float(np.sqrt(np.mean([np.sum((centres[k] - truth[k]) ** 2) for k in centres])))

    assert rms(windowed) <= rms(full) + 0.5 * flight.frame_gsd, (rms(windowed), rms(full))
    assert state.spilled and all(state.feats[i].descriptors is None for i in state.spilled)
    back = live._features(state, min(state.spilled))
    assert back.descriptors is not None and len(back.points) == len(back.descriptors) > 100
    assert any(abs(p.i - p.j) > lcfg.mosaic.neighbours for p in state.pairs)  # other line, matched when spilled
    assert any(not len(p.src) for p in state.pairs)  # point pairs of old pairs dropped
    live.remove_reduced(lcfg.preview_path)
    assert not (live.tiles_folder(lcfg.preview_path) / "features").exists()


def test_photos_without_recorded_height_match_the_other_line(flight, tmp_path: Path):
    """Photos without XMP (no relative altitude): the other line's frames are matched too, within the
    overlap reach of the flying height the verified pairs so far give (before, only the last
    `neighbours` frames to arrive)."""
    from uavmosaic.core.mosaic import live

    folder = tmp_path / "photos"
    shutil.copytree(flight.images_dir, folder)
    for p in folder.glob("*.jpg"):
        drop_xmp(p)
    cfg = MosaicConfig(images=str(folder), output=str(tmp_path / "m.tif"), camera_file=flight.camera_json, workers=1)
    lcfg = LiveConfig(cfg, refine_every=4)
    state = live.LiveState()
    for p in sorted(folder.glob("*.jpg")):
        live.add_photo(lcfg, state, p)
    assert all(f.height is None for f in state.frames)
    assert any(abs(p.i - p.j) > cfg.neighbours for p in state.pairs)
    live.remove_reduced(lcfg.preview_path)


def test_a_line_beyond_the_pair_radius_is_placed_in_the_preview(tmp_path: Path):
    """Three lines at 28 % sidelap without XMP: the previous line lies beyond the overlap reach of the
    mean footprint side, so the third line matched nothing of the second and waited to the end (16 of
    24 frames placed live); each frame with no earlier line's frame within reach now takes its nearest
    within three quarters of the footprint's long side, as the batch pairs do."""
    from uavmosaic.core.mosaic import live

    flight = sim.run_simulation(sim.SimulationConfig(
        seed=5, width=640, height=480, altitude=120.0, hfov_deg=50.0, lines=3, frames_per_line=8, sidelap=0.28,
        forward_overlap=0.62, tilt_jitter_deg=2.0, yaw_jitter_deg=5.0, buildings=8, water=False, gcp_targets=0),
        tmp_path / "flight")
    for p in Path(flight.images_dir).glob("*.jpg"):
        drop_xmp(p)
    cfg = MosaicConfig(images=flight.images_dir, output=str(tmp_path / "m.tif"), workers=1)
    lcfg = LiveConfig(cfg, refine_every=4)
    state = live.LiveState()
    for p in _photos(flight):
        live.add_photo(lcfg, state, p)
    live.update_preview(lcfg, state, [], len(state.frames))
    assert len(state.ground) == flight.frames
    assert {(p.i // 8, p.j // 8) for p in state.pairs if p.i // 8 != p.j // 8} >= {(1, 0), (2, 1)}
    acc = raster_accuracy(str(lcfg.preview_path), flight.orthophoto, window=24)
    assert acc.relative_rmse_m <= 2.5 * acc.gsd_m and acc.absolute_rmse_m <= 6.0 * acc.gsd_m, acc
