"""Photo metadata: EXIF (via Pillow) and DJI-style XMP, read into `PhotoMeta` and written by the simulator."""
from __future__ import annotations

import datetime as _dt
import io
import logging
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np
from PIL import ExifTags, Image, TiffImagePlugin

from ..errors import FileFormatError, InputError

log = logging.getLogger(__name__)

XMP_HEADER = b"http://ns.adobe.com/xap/1.0/\x00"
DJI_NS = "http://www.dji.com/drone-dji/1.0/"
# the camera attitude other vendors write (as ODM reads them): Camera:Yaw/Pitch/Roll of Pix4D's namespace
# (MicaSense, Sentera) or senseFly's, pitch 0 at nadir, and Sentera's Camera:AboveGroundAltitude
CAMERA_NS = ("http://pix4d.com/camera/1.0/", "http://ns.sensefly.com/Camera/1.0/")
IFD_EXIF = 0x8769
IFD_GPS = 0x8825
TAG = {name: code for code, name in ExifTags.TAGS.items()}
GPSTAG = {name: code for code, name in ExifTags.GPSTAGS.items()}
IMAGE_SUFFIXES = (".jpg", ".jpeg", ".tif", ".tiff", ".png")


@dataclass(frozen=True)
class PhotoMeta:
    """What a photo says about itself; every field may be missing (None)."""

    path: str
    width: int
    height: int
    lat: Optional[float] = None
    lon: Optional[float] = None
    gps_alt: Optional[float] = None
    relative_alt: Optional[float] = None
    focal_mm: Optional[float] = None
    focal_35mm: Optional[float] = None
    make: Optional[str] = None
    model: Optional[str] = None
    time: Optional[_dt.datetime] = None
    gimbal_pitch: Optional[float] = None
    gimbal_yaw: Optional[float] = None
    gimbal_roll: Optional[float] = None
    flight_yaw: Optional[float] = None
    rtk_std_lat: Optional[float] = None
    rtk_std_lon: Optional[float] = None
    rtk_std_alt: Optional[float] = None
    xmp: Optional[Dict[str, str]] = None
    focal_plane_x_res: Optional[float] = None  # EXIF FocalPlaneXResolution: pixels per unit
    focal_plane_unit: Optional[int] = None  # EXIF FocalPlaneResolutionUnit: 2 inch, 3 cm, 4 mm, 5 um

    @property
    def has_gps(self) -> bool:
        return self.lat is not None and self.lon is not None

    @property
    def yaw(self) -> Optional[float]:
        """Heading of the image top: gimbal yaw if recorded, else the aircraft's."""
        return self.gimbal_yaw if self.gimbal_yaw is not None else self.flight_yaw


# reading ----------------------------------------------------------------------------------
def _int(value) -> Optional[int]:
    try:
        return int(value)
    except (TypeError, ValueError):
        return None


def _ratio(value) -> Optional[float]:
    try:
        return float(value)
    except (TypeError, ValueError, ZeroDivisionError):
        return None


def _dms(values, ref) -> Optional[float]:
    if not values or len(values) != 3:
        return None
    deg = sum(_ratio(v) / d for v, d in zip(values, (1.0, 60.0, 3600.0)))
    return -deg if str(ref).strip().upper() in ("S", "W") else deg


def _xmp_bytes(img: Image.Image) -> Optional[bytes]:
    for marker, payload in getattr(img, "applist", []):
        if marker == "APP1" and payload.startswith(XMP_HEADER):
            return payload[len(XMP_HEADER):]
    raw = img.info.get("xmp") or img.info.get("XML:com.adobe.xmp")
    if isinstance(raw, str):
        raw = raw.encode("utf-8")
    return raw


def parse_xmp(packet: bytes) -> Dict[str, str]:
    """Flatten an XMP packet to {localname: text} (attributes and simple elements alike), each also
    under "{namespace}localname", where the local name alone is ambiguous (Camera:Pitch, DLS:Pitch)."""
    text = packet.strip(b"\x00").decode("utf-8", errors="replace")
    start = text.find("<x:xmpmeta")
    if start < 0:
        start = text.find("<rdf:RDF")
    end_tag = "</x:xmpmeta>" if "</x:xmpmeta>" in text else "</rdf:RDF>"
    end = text.find(end_tag)
    if start < 0 or end < 0:
        return {}
    try:
        root = ET.fromstring(text[start:end + len(end_tag)])
    except ET.ParseError as exc:
        log.warning("unreadable XMP packet (%s)", exc)
        return {}
    out: Dict[str, str] = {}
    for el in root.iter():
        for key, val in el.attrib.items():
            out[key.rsplit("}", 1)[-1]] = out[key] = val
        if el.text and el.text.strip() and len(el) == 0:
            out[el.tag.rsplit("}", 1)[-1]] = out[el.tag] = el.text.strip()
    return out


def _xmp_float(xmp: Dict[str, str], *names: str) -> Optional[float]:
    for n in names:
        if n in xmp:
            try:
                return float(xmp[n])
            except ValueError:
                continue
    return None


def _camera_xmp(xmp: Dict[str, str], name: str) -> Optional[float]:
    """The Camera:`name` value of a vendor's CAMERA_NS namespace, None without one."""
    return _xmp_float(xmp, *(f"{{{ns}}}{name}" for ns in CAMERA_NS))


def _attitude(xmp: Dict[str, str], make: Optional[str]) -> tuple:
    """(gimbal pitch, roll, yaw) in DJI's convention (pitch -90 at nadir): DJI's Gimbal*Degree, else
    the Camera:Pitch/Roll/Yaw of other vendors (pitch 0 at nadir; senseFly's roll of the other sign)."""
    pitch, roll, yaw = (_xmp_float(xmp, f"Gimbal{n}Degree") for n in ("Pitch", "Roll", "Yaw"))
    c_pitch, c_roll, c_yaw = (_camera_xmp(xmp, n) for n in ("Pitch", "Roll", "Yaw"))
    if pitch is None and c_pitch is not None:
        pitch = c_pitch - 90.0
    if roll is None and c_roll is not None:
        roll = -c_roll if (make or "").lower() == "sensefly" else c_roll
    return pitch, roll, yaw if yaw is not None else c_yaw


def read_photo_meta(path: str | Path) -> PhotoMeta:
    """Read size, EXIF GPS/focal/time and the XMP altitude and attitude (DJI's, or the Camera
    namespace of MicaSense, Sentera, Pix4D and senseFly) of one photo."""
    path = Path(path)
    try:
        with Image.open(path) as img:
            width, height = img.size
            exif = img.getexif()
            gps = exif.get_ifd(IFD_GPS) if exif else {}
            sub = exif.get_ifd(IFD_EXIF) if exif else {}
            packet = _xmp_bytes(img)
    except FileNotFoundError:
        raise InputError(f"photo not found: {path}") from None
    except (OSError, SyntaxError, ValueError) as exc:
        raise FileFormatError(f"{path}: not a readable image ({exc})") from None
    xmp = parse_xmp(packet) if packet else {}
    lat = _dms(gps.get(GPSTAG["GPSLatitude"]), gps.get(GPSTAG["GPSLatitudeRef"], "N"))
    lon = _dms(gps.get(GPSTAG["GPSLongitude"]), gps.get(GPSTAG["GPSLongitudeRef"], "E"))
    alt = _ratio(gps.get(GPSTAG["GPSAltitude"]))
    if alt is not None and gps.get(GPSTAG["GPSAltitudeRef"]) in (1, b"\x01"):
        alt = -alt
    stamp = sub.get(TAG["DateTimeOriginal"]) or exif.get(TAG["DateTime"]) if exif else None
    try:
        time = _dt.datetime.strptime(str(stamp).strip("\x00 "), "%Y:%m:%d %H:%M:%S") if stamp else None
    except ValueError:
        time = None
    subsec = str(sub.get(TAG["SubsecTimeOriginal"], "")).strip("\x00 ")
    if time is not None and subsec.isdigit():
        time += _dt.timedelta(seconds=float("0." + subsec))
    f35 = sub.get(TAG["FocalLengthIn35mmFilm"])
    make = (str(exif.get(TAG["Make"])).strip("\x00 ") or None) if exif and exif.get(TAG["Make"]) else None
    pitch, roll, yaw = _attitude(xmp, make)
    relative = _xmp_float(xmp, "RelativeAltitude")
    return PhotoMeta(
        path=str(path), width=width, height=height, lat=lat, lon=lon, gps_alt=alt,
        relative_alt=relative if relative is not None else _camera_xmp(xmp, "AboveGroundAltitude"),
        focal_mm=_ratio(sub.get(TAG["FocalLength"])),
        focal_35mm=_ratio(f35) if f35 else None,
        make=make,
        model=(str(exif.get(TAG["Model"])).strip("\x00 ") or None) if exif and exif.get(TAG["Model"]) else None,
        time=time,
        gimbal_pitch=pitch,
        gimbal_yaw=yaw,
        gimbal_roll=roll,
        flight_yaw=_xmp_float(xmp, "FlightYawDegree"),
        rtk_std_lat=_xmp_float(xmp, "RtkStdLat"),
        rtk_std_lon=_xmp_float(xmp, "RtkStdLon"),
        rtk_std_alt=_xmp_float(xmp, "RtkStdHgt"),
        xmp=xmp or None,
        focal_plane_x_res=_ratio(sub.get(TAG["FocalPlaneXResolution"])),
        focal_plane_unit=_int(sub.get(TAG["FocalPlaneResolutionUnit"])),
    )


def list_photos(folder: str | Path) -> list[Path]:
    """Image files of a folder in name order (`capture_order` gives the flight sequence); hidden files (macOS '._' resource
    forks, our own '.partial' outputs) are not photos."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"photo folder not found: {folder}")
    photos = sorted(p for p in folder.iterdir()
                    if p.suffix.lower() in IMAGE_SUFFIXES and p.is_file() and not p.name.startswith("."))
    if not photos:
        raise InputError(f"no photos (JPEG/TIFF/PNG) in {folder}")
    return photos


def capture_order(metas: Sequence[Optional[PhotoMeta]]) -> List[int]:
    """Indices of photos (given in name order) in the order they were taken: by EXIF time when every
    readable photo carries one and the times tell them apart, name order breaking ties (DJI stamps
    whole seconds). Renamed photos, or two card folders merged (DJI_0999 then DJI_0001), are then
    still a sequence. Unreadable photos (None, skipped anyway) go last, in name order."""
    readable = [k for k, m in enumerate(metas) if m is not None]
    times = {k: metas[k].time for k in readable}
    if None in times.values() or len(set(times.values())) < 2:
        return list(range(len(metas)))
    return sorted(readable, key=lambda k: (times[k], k)) + [k for k, m in enumerate(metas) if m is None]


# writing ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class PhotoTags:
    """Tags the simulator writes, in DJI's layout."""

    lat: float
    lon: float
    abs_alt: float
    rel_alt: float
    focal_mm: float
    focal_35mm: int
    time: _dt.datetime
    gimbal_pitch: Optional[float]  # None: no attitude in the XMP
    gimbal_yaw: float
    gimbal_roll: Optional[float]
    flight_yaw: float
    make: str = "UAV Mosaic"
    model: str = "SimCam"
    focal_plane_px_per_mm: Optional[float] = None  # written as DSLRs do when the model is not in the sensor database


def _rational(x: float, limit: int = 1000000) -> TiffImagePlugin.IFDRational:
    fr = Fraction(x).limit_denominator(limit)
    return TiffImagePlugin.IFDRational(fr.numerator, fr.denominator)


def _to_dms(value: float) -> tuple:
    value = abs(value)
    d = int(value)
    m = int((value - d) * 60)
    s = (value - d - m / 60.0) * 3600.0
    return (_rational(d, 1), _rational(m, 1), _rational(round(s, 6), 1000000))


def build_exif(tags: PhotoTags) -> Image.Exif:
    exif = Image.Exif()
    exif[TAG["Make"]] = tags.make
    exif[TAG["Model"]] = tags.model
    exif[TAG["DateTime"]] = tags.time.strftime("%Y:%m:%d %H:%M:%S")
    sub: dict = {}
    sub[TAG["DateTimeOriginal"]] = tags.time.strftime("%Y:%m:%d %H:%M:%S")
    sub[TAG["FocalLength"]] = _rational(tags.focal_mm, 1000)
    sub[TAG["FocalLengthIn35mmFilm"]] = int(tags.focal_35mm)
    if tags.focal_plane_px_per_mm:
        sub[TAG["FocalPlaneXResolution"]] = _rational(tags.focal_plane_px_per_mm, 1000)
        sub[TAG["FocalPlaneYResolution"]] = _rational(tags.focal_plane_px_per_mm, 1000)
        sub[TAG["FocalPlaneResolutionUnit"]] = 4
    gps: dict = {}
    gps[GPSTAG["GPSVersionID"]] = b"\x02\x03\x00\x00"
    gps[GPSTAG["GPSLatitudeRef"]] = "N" if tags.lat >= 0 else "S"
    gps[GPSTAG["GPSLatitude"]] = _to_dms(tags.lat)
    gps[GPSTAG["GPSLongitudeRef"]] = "E" if tags.lon >= 0 else "W"
    gps[GPSTAG["GPSLongitude"]] = _to_dms(tags.lon)
    gps[GPSTAG["GPSAltitudeRef"]] = b"\x00" if tags.abs_alt >= 0 else b"\x01"
    gps[GPSTAG["GPSAltitude"]] = _rational(abs(tags.abs_alt), 1000)
    exif[IFD_EXIF] = sub  # nested dicts are written as sub-IFDs by every Pillow we support
    exif[IFD_GPS] = gps
    return exif


def build_xmp(tags: PhotoTags) -> bytes:
    """A DJI-style XMP packet (drone-dji namespace, attribute form as DJI writes it)."""
    attrs = {
        "AbsoluteAltitude": f"{tags.abs_alt:+.2f}", "RelativeAltitude": f"{tags.rel_alt:+.2f}",
        "GimbalRollDegree": tags.gimbal_roll, "GimbalYawDegree": tags.gimbal_yaw,
        "GimbalPitchDegree": tags.gimbal_pitch, "FlightRollDegree": "+0.00",
        "FlightYawDegree": f"{tags.flight_yaw:+.2f}", "FlightPitchDegree": "+0.00",
    }
    attrs = {k: f"{v:+.2f}" if isinstance(v, float) else v for k, v in attrs.items() if v is not None}
    body = " ".join(f'drone-dji:{k}="{v}"' for k, v in attrs.items())
    xml = (
        '<?xpacket begin="\ufeff" id="W5M0MpCehiHzreSzNTczkc9d"?>'
        '<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF '
        'xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">'
        f'<rdf:Description rdf:about="" xmlns:drone-dji="{DJI_NS}" {body}/>'
        '</rdf:RDF></x:xmpmeta><?xpacket end="w"?>'
    )
    return xml.encode("utf-8")


def insert_app1(jpeg: bytes, payload: bytes) -> bytes:
    """Insert an APP1 segment right after SOI/APP0/APP1-EXIF of a JPEG byte string."""
    if jpeg[:2] != b"\xff\xd8":
        raise FileFormatError("not a JPEG stream")
    pos = 2
    while jpeg[pos] == 0xFF and jpeg[pos + 1] in (0xE0, 0xE1):
        pos += 2 + int.from_bytes(jpeg[pos + 2:pos + 4], "big")
    seg = b"\xff\xe1" + (len(payload) + 2).to_bytes(2, "big") + payload
    return jpeg[:pos] + seg + jpeg[pos:]


def write_jpeg(path: str | Path, rgb: np.ndarray, tags: PhotoTags, quality: int = 92) -> None:
    """Write an RGB uint8 array as JPEG with EXIF and DJI XMP."""
    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="JPEG", quality=quality, exif=build_exif(tags).tobytes())
    data = insert_app1(buf.getvalue(), XMP_HEADER + build_xmp(tags))
    Path(path).write_bytes(data)


