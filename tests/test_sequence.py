"""The flight sequence is the order the photos were taken (EXIF time), not their names: renamed
photos or merged card folders give the same mosaic and track (both stacks)."""
from __future__ import annotations

import datetime as dt
import random
import shutil
from pathlib import Path

import numpy as np
import pytest
import rasterio

from uavmosaic.core import simulation as sim
from uavmosaic.core.io.metadata import PhotoMeta, capture_order, read_photo_meta
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.navigation.tracking import flight_photos
from uavmosaic.core.simulation.jpeg import drop_xmp

FLIGHT = dict(seed=5, width=320, height=240, lines=2, frames_per_line=7, buildings=3, water=False)


def _meta(name: str, time) -> PhotoMeta:
    return PhotoMeta(name, 320, 240, time=time)


def test_capture_order_rule() -> None:
    t0 = dt.datetime(2026, 5, 1, 10, 0, 0)
    at = [t0 + dt.timedelta(seconds=s) for s in (4, 0, 2, 2)]
    assert capture_order([_meta(str(k), t) for k, t in enumerate(at)]) == [1, 2, 3, 0]  # ties keep name order
    assert capture_order([_meta("a", at[0]), None, _meta("c", at[1])]) == [2, 0, 1]  # unreadable last
    assert capture_order([_meta("a", at[0]), _meta("b", None), _meta("c", at[1])]) == [0, 1, 2]  # a photo without time
    assert capture_order([_meta("a", t0), _meta("b", t0)]) == [0, 1]  # times that do not tell them apart


def test_subsecond_time_is_read(tmp_path: Path) -> None:
    from test_orientation import rewrite_exif

    flight = sim.run_simulation(sim.SimulationConfig(seed=2, width=160, height=120, lines=1, frames_per_line=2,
                                                     buildings=0, water=False), tmp_path / "f")
    photo = sorted(Path(flight.images_dir).glob("*.jpg"))[0]
    before = read_photo_meta(photo).time
    rewrite_exif(photo, lambda exif: exif.get_ifd(0x8769).update({37521: "25"}))
    assert read_photo_meta(photo).time - before == dt.timedelta(seconds=0.25)


@pytest.fixture(scope="module")
def renamed(tmp_path_factory: pytest.TempPathFactory):
    """(the simulated flight's photos, the same photos renamed in a shuffled order, XMP dropped from both:
    without a recorded height the sequence alone picks the first pairs matched)."""
    flight = sim.run_simulation(sim.SimulationConfig(**FLIGHT), tmp_path_factory.mktemp("seq") / "flight")
    photos = sorted(Path(flight.images_dir).glob("*.jpg"))
    for p in photos:
        drop_xmp(p)
    shuffled = tmp_path_factory.mktemp("seq_renamed") / "photos"
    shuffled.mkdir()
    order = list(range(len(photos)))
    random.Random(0).shuffle(order)
    for new, k in enumerate(order):
        shutil.copy2(photos[k], shuffled / f"IMG_{new:04d}.jpg")
    return Path(flight.images_dir), shuffled, [f"IMG_{order.index(k):04d}.jpg" for k in range(len(photos))]


def test_renamed_photos_give_the_same_mosaic(renamed, tmp_path: Path) -> None:
    plain, shuffled, _ = renamed
    pixels = []
    for folder in (plain, shuffled):
        out = tmp_path / f"{folder.parent.name}.tif"
        report = build_orthomosaic(MosaicConfig(images=str(folder), output=str(out), workers=1))
        assert report.placed == len(list(folder.glob("*.jpg")))
        with rasterio.open(out) as ds:
            pixels.append((ds.transform, ds.read()))
    assert pixels[0][0] == pixels[1][0]
    assert np.array_equal(pixels[0][1], pixels[1][1])


def test_track_follows_the_capture_order(renamed) -> None:
    _, shuffled, taken = renamed
    paths, metas = flight_photos(str(shuffled))
    assert [p.name for p in paths] == taken
    assert all(a.time < b.time for a, b in zip(metas, metas[1:]))
