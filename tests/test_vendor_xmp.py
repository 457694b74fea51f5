"""Camera attitude and height from other vendors' XMP (the Camera namespace of MicaSense, Sentera and
Pix4D, and senseFly's), read into DJI's convention as ODM reads them (both stacks)."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from uavmosaic.core.simulation.jpeg import drop_xmp
from uavmosaic.core import simulation as sim
from uavmosaic.core.io.metadata import XMP_HEADER, insert_app1, read_photo_meta
from uavmosaic.core.mosaic import transforms
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic

PIX4D = "http://pix4d.com/camera/1.0/"
SENSEFLY = "http://ns.sensefly.com/Camera/1.0/"
DLS = "http://micasense.com/DLS/1.0/"  # MicaSense's light sensor: its own Yaw/Pitch/Roll, not the camera's


def as_camera_xmp(path: Path, ns: str, senseFly_roll: bool = False) -> None:
    """Replace the photo's DJI XMP by the Camera:Yaw/Pitch/Roll (pitch 0 at nadir) and, for Pix4D's
    namespace, Camera:AboveGroundAltitude of the same values, beside a DLS attitude that must be ignored."""
    meta = read_photo_meta(path)
    roll = -meta.gimbal_roll if senseFly_roll else meta.gimbal_roll
    height = f' Camera:AboveGroundAltitude="{meta.relative_alt:.2f}"' if ns == PIX4D else ""
    packet = ('<?xpacket begin="" id="W5M0MpCehiHzreSzNTczkc9d"?><x:xmpmeta xmlns:x="adobe:ns:meta/">'
              '<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">'
              f'<rdf:Description rdf:about="" xmlns:Camera="{ns}" xmlns:DLS="{DLS}" '
              f'Camera:Yaw="{meta.gimbal_yaw:.2f}" Camera:Pitch="{meta.gimbal_pitch + 90:.2f}" '
              f'Camera:Roll="{roll:.2f}"{height} DLS:Yaw="123.0" DLS:Pitch="-7.0" DLS:Roll="9.0"/>'
              '</rdf:RDF></x:xmpmeta><?xpacket end="w"?>').encode()
    drop_xmp(path)
    path.write_bytes(insert_app1(path.read_bytes(), XMP_HEADER + packet))


@pytest.fixture(scope="module")
def flight(tmp_path_factory: pytest.TempPathFactory):
    return sim.run_simulation(sim.SimulationConfig(seed=12, width=320, height=240, lines=2, frames_per_line=4,
                                                   buildings=2, water=False, tilt_jitter_deg=4.0, gcp_targets=0),
                              tmp_path_factory.mktemp("vendor") / "flight")


@pytest.mark.parametrize("ns, negate", [(PIX4D, False), (SENSEFLY, True)])
def test_camera_namespace_attitude_reads_as_djis(flight, tmp_path: Path, ns: str, negate: bool) -> None:
    from test_orientation import rewrite_exif

    photo = sorted(Path(flight.images_dir).glob("*.jpg"))[1]
    dji = read_photo_meta(photo)
    other = tmp_path / photo.name
    shutil.copyfile(photo, other)
    if negate:
        rewrite_exif(other, lambda exif: exif.__setitem__(0x010F, "senseFly"))  # Make
    as_camera_xmp(other, ns, senseFly_roll=negate)
    got = read_photo_meta(other)
    assert abs(dji.gimbal_pitch + 90) > 0.5 and abs(dji.gimbal_roll) > 0.1  # a tilted frame: signs matter
    assert got.gimbal_pitch == pytest.approx(dji.gimbal_pitch, abs=0.006)
    assert got.gimbal_roll == pytest.approx(dji.gimbal_roll, abs=0.006)
    assert got.gimbal_yaw == pytest.approx(dji.gimbal_yaw, abs=0.006)
    assert got.relative_alt == (pytest.approx(dji.relative_alt, abs=0.006) if ns == PIX4D else None)


def test_a_flight_with_camera_namespace_xmp_is_mosaicked_as_with_djis(flight, tmp_path: Path) -> None:
    """The same photos, their DJI XMP rewritten as MicaSense/Sentera write it: the same frames,
    placed the same (the attitude priors and heights are the same numbers)."""
    folder = tmp_path / "photos"
    shutil.copytree(flight.images_dir, folder)
    for p in folder.glob("*.jpg"):
        as_camera_xmp(p, PIX4D)
    runs = [build_orthomosaic(MosaicConfig(images=str(src), output=str(tmp_path / f"{name}.tif"), workers=1))
            for name, src in (("dji", flight.images_dir), ("camera", folder))]
    dji, camera = (json.loads(Path(r.report).read_text())["frames"] for r in runs)
    assert all(f["placed"] for f in dji) and len(dji) == len(camera) == flight.frames
    corners = np.array([[0.0, 0.0], [320.0, 0.0], [0.0, 240.0], [320.0, 240.0]])
    for a, b in zip(dji, camera):
        assert b["placed"]
        moved = transforms.apply(np.array(a["to_ground"]), corners) - transforms.apply(np.array(b["to_ground"]), corners)
        assert np.abs(moved).max() < 0.01, (a["file"], moved)  # metres
