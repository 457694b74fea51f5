"""Photos tagged with an EXIF Orientation are read in their sensor's frame, as their EXIF size, XMP
attitude and camera describe them (OpenCV alone would turn them), by every reader (both stacks)."""
from __future__ import annotations

import shutil
import struct
from pathlib import Path
from typing import Callable

import cv2
import numpy as np
import pytest
import rasterio
from PIL import Image

from uavmosaic.core import simulation as sim
from uavmosaic.core.camera.model import Camera
from uavmosaic.core.io.metadata import read_photo_meta
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.features import read_gray, read_rgb
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.simulation.jpeg import rewrite_segments

FLIGHT = dict(seed=11, width=320, height=240, lines=1, frames_per_line=6, buildings=3, water=False)
ROTATED = 6  # "the 0th row is the visual right-hand side": a viewer turns it 90 degrees clockwise


def rewrite_exif(path: Path, edit: Callable[[Image.Exif], None]) -> None:
    """Apply `edit` to the photo's EXIF in place, its pixels and XMP untouched, its GPS and camera tags kept."""
    with Image.open(path) as img:
        exif = img.getexif()
        for sub_ifd in (0x8825, 0x8769):  # GPS and Exif IFDs: loaded, so they are written back
            exif.get_ifd(sub_ifd)
    edit(exif)
    payload = exif.tobytes()

    def change(segment: bytes) -> bytes:
        if segment[1] == 0xE1 and segment[4:10] == b"Exif\x00\x00":
            return segment[:2] + struct.pack(">H", len(payload) + 2) + payload
        return segment
    rewrite_segments(path, change)


def tag_orientation(path: Path, orientation: int) -> None:
    """Give the photo an EXIF Orientation, its pixels and other tags untouched."""
    rewrite_exif(path, lambda exif: exif.__setitem__(0x0112, orientation))


@pytest.fixture(scope="module")
def flights(tmp_path_factory: pytest.TempPathFactory):
    """(plain photos, the same photos with every other one tagged as turned)."""
    flight = sim.run_simulation(sim.SimulationConfig(**FLIGHT), tmp_path_factory.mktemp("orient") / "flight")
    tagged = tmp_path_factory.mktemp("orient_tagged") / "photos"
    shutil.copytree(flight.images_dir, tagged)
    for p in sorted(tagged.glob("*.jpg"))[::2]:
        tag_orientation(p, ROTATED)
    return Path(flight.images_dir), tagged


def test_tagging_keeps_pixels_and_metadata(flights) -> None:
    plain, tagged = flights
    first = sorted(tagged.glob("*.jpg"))[0]
    with Image.open(first) as img:
        assert img.getexif().get(0x0112) == ROTATED
    a, b = read_photo_meta(plain / first.name), read_photo_meta(first)
    assert (a.width, a.height, a.lat, a.lon, a.relative_alt, a.gimbal_yaw) == \
        (b.width, b.height, b.lat, b.lon, b.relative_alt, b.gimbal_yaw)
    assert cv2.imread(str(first)).shape[:2] == (FLIGHT["width"], FLIGHT["height"])  # OpenCV turns it by default


def test_readers_keep_the_sensor_frame(flights) -> None:
    plain, tagged = flights
    first = sorted(tagged.glob("*.jpg"))[0]
    cam = Camera(fx=300.0, fy=300.0, cx=160.0, cy=120.0, width=FLIGHT["width"], height=FLIGHT["height"])
    gray, reduce, _ = read_gray(str(first), cam, 1.0)
    assert gray.shape == (FLIGHT["height"], FLIGHT["width"]) and reduce == 1
    assert np.array_equal(gray, read_gray(str(plain / first.name), cam, 1.0)[0])
    for reduce in (1, 2):
        assert np.array_equal(read_rgb(str(first), reduce), read_rgb(str(plain / first.name), reduce))


def test_tagged_photos_give_the_same_mosaic(flights, tmp_path: Path) -> None:
    plain, tagged = flights
    out = {}
    for name, folder in (("plain", plain), ("tagged", tagged)):
        r = build_orthomosaic(MosaicConfig(images=str(folder), output=str(tmp_path / f"{name}.tif")))
        assert r.placed == FLIGHT["frames_per_line"] and r.skipped == 0, name
        with rasterio.open(r.output) as src:
            out[name] = src.read()
    assert out["plain"].shape == out["tagged"].shape
    assert np.array_equal(out["plain"], out["tagged"])
