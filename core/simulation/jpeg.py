"""Editing a photo's JPEG segments, its entropy-coded image data untouched: how tests and benches
turn the simulator's photos into those of other drones (no XMP, another EXIF, other pixels)."""
from __future__ import annotations

import struct
from pathlib import Path
from typing import Callable, List, Optional, Tuple

from ..io.metadata import XMP_HEADER


def segments(data: bytes) -> Tuple[List[bytes], bytes]:
    """The segments of a JPEG after its start marker, up to its start of scan, and the rest (the scan onwards)."""
    pos, out = 2, []
    while data[pos] == 0xFF and data[pos + 1] != 0xDA:
        n = struct.unpack(">H", data[pos + 2:pos + 4])[0]
        out.append(data[pos:pos + 2 + n])
        pos += 2 + n
    return out, data[pos:]


def rewrite_segments(path: Path, change: Callable[[bytes], Optional[bytes]]) -> None:
    """Pass each segment before the image data through `change` (None drops it), in place."""
    data = Path(path).read_bytes()
    parts, scan = segments(data)
    kept = [s for s in (change(seg) for seg in parts) if s is not None]
    Path(path).write_bytes(data[:2] + b"".join(kept) + scan)


def is_xmp(segment: bytes) -> bool:
    return segment[1] == 0xE1 and segment[4:4 + len(XMP_HEADER)] == XMP_HEADER


def drop_xmp(path: Path) -> None:
    """The photo without its XMP packet (DJI's relative altitude and gimbal attitude), as most other
    drones write none; EXIF and pixels untouched."""
    rewrite_segments(path, lambda seg: None if is_xmp(seg) else seg)
