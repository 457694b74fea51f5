"""SCHEDULER: the same mosaic in-process, on a dask LocalCluster (local:2), on a running cluster
(tcp://), tile by tile, with a worker killed mid-run, cancelled, and through qgis_process."""
from __future__ import annotations

import os
import signal
from pathlib import Path

import cv2
import numpy as np
import pytest

pytest.importorskip("distributed")

ALG = "uavmosaic:build_orthomosaic"


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    from uavmosaic.core.simulation import SimulationConfig, run_simulation

    cfg = SimulationConfig(width=320, height=240, lines=2, frames_per_line=5, buildings=4, water=False, seed=2)
    return run_simulation(cfg, tmp_path_factory.mktemp("sched_flight"))


@pytest.fixture(scope="module")
def in_process(flight, tmp_path_factory):
    from uavmosaic.core.mosaic.config import MosaicConfig
    from uavmosaic.core.mosaic.pipeline import build_orthomosaic

    out = tmp_path_factory.mktemp("sched_ref") / "ref.tif"
    build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(out), camera_file=flight.camera_json))
    return out


def _config(flight, out: Path, scheduler: str):
    from uavmosaic.core.mosaic.config import MosaicConfig

    return MosaicConfig(images=flight.images_dir, output=str(out), camera_file=flight.camera_json, scheduler=scheduler)


def assert_same_mosaic(path: Path, ref: Path) -> None:
    """Same grid, CRS, tiling and overviews, and the image within 0.1 GSD of the reference."""
    import rasterio

    with rasterio.open(path) as a, rasterio.open(ref) as b:
        assert (a.width, a.height, a.count, a.crs) == (b.width, b.height, b.count, b.crs)
        assert a.profile["tiled"] and a.block_shapes == b.block_shapes and a.overviews(1) == b.overviews(1)
        gsd = b.transform.a
        assert abs(a.transform.c - b.transform.c) < 0.1 * gsd and abs(a.transform.f - b.transform.f) < 0.1 * gsd
        x, y = a.read(), b.read()
    grey = [cv2.cvtColor(np.ascontiguousarray(im[:3].transpose(1, 2, 0)), cv2.COLOR_RGB2GRAY).astype(np.float64)
            for im in (x, y)]
    (dx, dy), _ = cv2.phaseCorrelate(*grey)
    assert np.hypot(dx, dy) < 0.1, (dx, dy)
    assert np.mean(x[3] == y[3]) > 0.99 and np.mean(np.abs(x[:3].astype(int) - y[:3]) <= 2) > 0.99
    assert not [p for p in path.parent.iterdir() if p.name.startswith(f".{path.stem}.")]  # no tile folder, no partial


def test_scheduler_text_parsed_or_refused():
    from uavmosaic.core.errors import InputError
    from uavmosaic.core.mosaic.cluster import Scheduler, parse_scheduler
    from uavmosaic.core.mosaic.config import MosaicConfig

    assert parse_scheduler("") == parse_scheduler("  ") == Scheduler()
    assert parse_scheduler("local:3") == Scheduler("local", 3)
    assert parse_scheduler("tcp://10.0.0.5:8786") == Scheduler("remote", address="tcp://10.0.0.5:8786")
    for bad in ("local", "local:0", "local:x", "tcp://host", "http://host:8786", "dask"):
        with pytest.raises(InputError, match=f"scheduler '{bad}' is not understood.*local:N.*tcp://host:port"):
            MosaicConfig(images="/p", output="/o.tif", scheduler=bad)


def test_tiles_assemble_to_the_in_process_mosaic(flight, in_process, tmp_path):
    """composite_tiled with small tiles (context across tile edges) writes composite()'s pixels."""
    from uavmosaic.core.mosaic import pipeline
    from uavmosaic.core.mosaic.cluster import ThreadMapper
    from uavmosaic.core.mosaic.solve import place_frames
    from uavmosaic.core.mosaic.tiles import composite_tiled
    from uavmosaic.core.progress import Monitor
    import rasterio

    cfg = _config(flight, tmp_path / "threads.tif", "")
    survey, gcps, cam = pipeline.read_survey(cfg)
    feats, usable, reasons = pipeline.extract_features(cfg, survey.frames, cam, Monitor())
    pairs = pipeline.match_frames(cfg, survey.frames, feats, usable, cam, Monitor())
    sol = place_frames(cfg, survey, cam, pairs, usable, reasons, gcps)
    done = pipeline.compose(cfg, survey, sol.camera, pairs, feats, sol, Monitor())
    tiled = tmp_path / "tiled.tif"
    labels = composite_tiled(done.placed, sol.camera, done.grid, tiled, done.crs_wkt, ThreadMapper(2), cfg.feather_px,
                             tile=150)
    assert np.array_equal(labels, done.labels)
    with rasterio.open(tiled) as a, rasterio.open(cfg.output) as b:
        assert a.profile == b.profile and a.overviews(1) == b.overviews(1)
        x, y = a.read().astype(int), b.read().astype(int)
    assert np.mean(np.abs(x - y) <= 1) > 0.999 and x[3].sum() > 0.5 * 255 * x[3].size


def test_tiles_plan_covers_the_grid_once_in_even_blocks(tmp_path):
    from types import SimpleNamespace

    from uavmosaic.core.mosaic.tiles import plan_tiles

    for cols, rows, count in ((2250, 3901, 6), (9000, 9000, 4), (300, 200, 6), (5000, 700, 8)):
        tiles = plan_tiles(SimpleNamespace(cols=cols, rows=rows), tmp_path, 2048, count)
        cover = np.zeros((rows, cols), int)
        for t in tiles:
            cover[t.r0:t.r1, t.c0:t.c1] += 1
            assert t.r1 - t.r0 <= 2048 and t.c1 - t.c0 <= 2048 and t.r0 % 512 == 0 and t.c0 % 512 == 0
        assert (cover == 1).all() and len({t.path for t in tiles}) == len(tiles)
        assert len(tiles) >= min(count, -(-cols // 2048) * -(-rows // 512))  # rows cut finer to reach count
    widths = {t.c1 - t.c0 for t in plan_tiles(SimpleNamespace(cols=2250, rows=3901), tmp_path, 2048, 6)}
    assert max(widths) < 2048 and min(widths) > 512  # not a 2048 px tile and a 202 px sliver


def test_cluster_chunks_cover_the_items_in_order_big_first():
    from uavmosaic.core.mosaic.cluster import MAX_CHUNK, chunk_sizes

    assert chunk_sizes(0, 2) == [] and chunk_sizes(1, 2) == [1] and chunk_sizes(3, 8) == [1, 1, 1]
    for n, workers in ((203, 2), (10, 2), (1000, 3), (7, 1)):
        sizes = chunk_sizes(n, workers)
        assert sum(sizes) == n and sizes == sorted(sizes, reverse=True) and max(sizes) <= MAX_CHUNK
        assert sizes[-1] <= 2
    assert len(chunk_sizes(203, 2)) < 30


def test_workers_are_spawned_where_the_forkserver_is_not_as_expected(monkeypatch):
    """The forkserver path uses multiprocessing's private server; a Python without it (or with
    one already running) gets spawned workers, as dask's default, not an error."""
    pytest.importorskip("distributed")
    from multiprocessing import forkserver

    from uavmosaic.core.mosaic import cluster

    monkeypatch.setattr(forkserver, "_forkserver", object())
    with cluster._forkserver({}) as config:
        assert config == {}


def test_chunked_tasks_resolve_held_results_and_shared_objects():
    """A chunk's items may hold results of other chunks (Held) and shared objects: each item's task
    sees the values, in order; as_done and gather give the same."""
    from uavmosaic.core.mosaic.cluster import Scheduler, open_mapper

    with open_mapper(Scheduler("local", 2)) as mapper:
        held, lights = mapper.map_held(_square, list(range(40)), _negate)
        assert lights == [-k * k for k in range(40)] and mapper.gather(held[5:7]) == [25, 36]
        shared = mapper.share(1000)
        out = mapper.map(_total, [(k, [held[k], held[39 - k]], shared) for k in range(40)])
        assert out == [k + k * k + (39 - k) ** 2 + 1000 for k in range(40)]
        assert sorted(mapper.as_done(_square, [3, 4])) == [(0, 9), (1, 16)]


def _square(x):
    return x * x


def _negate(x):
    return -x


def _total(job):
    k, (a, b), shared = job
    return k + a + b + shared


def test_features_stay_on_the_workers_and_match_as_in_process(flight, tmp_path):
    """On a cluster the client holds light copies (thumbnail and sharpness: no keypoints or descriptors)
    and futures; matching on the futures verifies the in-process pairs."""
    from uavmosaic.core.mosaic import pipeline
    from uavmosaic.core.mosaic.cluster import Scheduler, open_mapper
    from uavmosaic.core.progress import Monitor

    cfg = _config(flight, tmp_path / "x.tif", "")
    survey, _, cam = pipeline.read_survey(cfg)
    frames = survey.frames
    ref, usable, _ = pipeline.extract_features(cfg, frames, cam, Monitor())
    ref_pairs = pipeline.match_frames(cfg, frames, ref, usable, cam, Monitor())
    with open_mapper(Scheduler("local", 2)) as mapper:
        feats, held, usable2, _ = pipeline.extract_held(cfg, frames, cam, Monitor(), mapper)
        assert usable2 == usable
        assert all(f.descriptors is None and not len(f.points) and np.array_equal(f.thumbnail, r.thumbnail)
                   and f.sharpness == r.sharpness for f, r in zip(feats, ref))  # only what the gains need
        assert {type(h).__name__ for h in held} == {"Held"}
        assert len({h.chunk.key for h in held}) < len(held)  # fewer tasks than frames
        pairs = pipeline.match_frames(cfg, frames, held, usable2, cam, Monitor(), mapper)
        full = mapper.gather(held)
    assert all(np.array_equal(f.descriptors, r.descriptors) for f, r in zip(full, ref))
    assert [(p.i, p.j, p.inliers) for p in pairs] == [(p.i, p.j, p.inliers) for p in ref_pairs]
    assert all(np.allclose(p.transform, q.transform, atol=1e-9) for p, q in zip(pairs, ref_pairs))


def _extraction_page_faults(path: str) -> int:
    """Minor page faults of this process over three SIFT feature extractions of the photo at `path`:
    the least of five such rounds (a busy machine only adds faults: another thread's allocations, a
    heap trimmed meanwhile; the mmap threshold's effect is in every round)."""
    import resource

    from uavmosaic.core.camera.model import Camera
    from uavmosaic.core.mosaic.features import extract

    img = cv2.imread(path)
    cam = Camera(img.shape[1], img.shape[0], 500.0, 500.0, img.shape[1] / 2, img.shape[0] / 2)
    extract(path, cam)
    rounds = []
    for _ in range(5):
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        for _ in range(3):
            extract(path, cam)
        rounds.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
    return min(rounds)


def test_cluster_tasks_reuse_big_buffers_and_leave_the_environment_as_it_was(flight):
    """dask starts its workers with MALLOC_TRIM_THRESHOLD_ set, which makes glibc map every big buffer
    afresh, faulted in page by page; the mapper's tasks get them reused (as in this process), and the
    variables the nannies write into this process's environment are gone once the cluster is closed."""
    from uavmosaic.core.mosaic.cluster import Scheduler, open_mapper

    photo = str(sorted(Path(flight.images_dir).glob("*.jpg"))[0])
    before = dict(os.environ)
    with open_mapper(Scheduler("local", 1)) as mapper:
        raw = mapper.client.submit(_extraction_page_faults, photo, pure=False).result()  # not a mapper task
        tuned = mapper.map(_extraction_page_faults, [photo])[0]
    assert dict(os.environ) == before
    here = _extraction_page_faults(photo)
    assert tuned < raw / 3
    assert tuned < 2 * here + 1000


def test_local_cluster_gives_the_in_process_mosaic(flight, in_process, tmp_path):
    from uavmosaic.core.mosaic.pipeline import build_orthomosaic

    res = build_orthomosaic(_config(flight, tmp_path / "local.tif", "local:2"))
    assert res.placed == 10
    assert_same_mosaic(tmp_path / "local.tif", in_process)


def test_running_cluster_by_address_and_a_worker_killed_mid_run(flight, in_process, tmp_path):
    """tcp://: a cluster started beforehand; one of its worker processes is killed once features
    are under way: its tasks are rerun elsewhere and the mosaic is still the in-process one."""
    import psutil
    from distributed import LocalCluster

    from uavmosaic.core.mosaic.pipeline import build_orthomosaic
    from uavmosaic.core.progress import Monitor

    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None, processes=True,
                      env={"PYTHONPATH": str(Path(__import__("uavmosaic").__path__[0]).parent)}) as cluster:
        killed = []

        def kill_one(fraction):
            if fraction > 0.05 and not killed:
                workers = [p for p in psutil.Process().children(recursive=True) if "resource_tracker" not in
                           " ".join(p.cmdline())]
                os.kill(workers[0].pid, signal.SIGKILL)
                killed.append(workers[0].pid)

        res = build_orthomosaic(_config(flight, tmp_path / "remote.tif", cluster.scheduler_address), Monitor(kill_one))
    assert killed and res.placed == 10
    assert_same_mosaic(tmp_path / "remote.tif", in_process)


def test_cancel_stops_the_cluster_and_writes_nothing(flight, tmp_path):
    from uavmosaic.core.errors import CancelledError
    from uavmosaic.core.mosaic.pipeline import build_orthomosaic
    from uavmosaic.core.progress import Monitor

    asked = []
    mon = Monitor(lambda f: asked.append(f) if f > 0.1 else None, lambda: bool(asked))
    with pytest.raises(CancelledError):
        build_orthomosaic(_config(flight, tmp_path / "cancelled.tif", "local:2"), mon)
    assert not list(tmp_path.iterdir())


def test_no_scheduler_at_the_address(flight, tmp_path):
    from uavmosaic.core.errors import InputError
    from uavmosaic.core.mosaic.pipeline import build_orthomosaic

    with pytest.raises(InputError, match="no dask scheduler answers at tcp://127.0.0.1:9"):
        build_orthomosaic(_config(flight, tmp_path / "none.tif", "tcp://127.0.0.1:9"))


@pytest.mark.qgis
def test_local_cluster_through_qgis_process(qgis_process, flight, in_process, tmp_path):
    """Under qgis_process (whose sys.executable is not a Python) the workers run Debian's python3."""
    out = tmp_path / "qp.tif"
    res = qgis_process(ALG, INPUT=flight.images_dir, CAMERA=flight.camera_json, OUTPUT=str(out),
                       SCHEDULER="local:2")["results"]
    assert int(res["PLACED"]) == 10
    assert_same_mosaic(out, in_process)
    with pytest.raises(RuntimeError, match="scheduler 'local:two' is not understood"):
        qgis_process(ALG, INPUT=flight.images_dir, OUTPUT=str(tmp_path / "bad.tif"), SCHEDULER="local:two")
