"""Folder watching for the live mosaic: photos count as arrived once their size has been stable for a
while; temporary and hidden names are ignored; non-photos and duplicates are reported once, with a reason."""
from __future__ import annotations

import hashlib
import logging
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from ..errors import InputError
from .metadata import IMAGE_SUFFIXES

log = logging.getLogger(__name__)

TEMPORARY_SUFFIXES = (".part", ".tmp", ".partial", ".crdownload", ".download", ".filepart")
HASH_BYTES = 1 << 16  # head and tail of a file identify a re-sent photo without reading all of it


@dataclass(frozen=True)
class Arrivals:
    """One poll's outcome: photos that have just arrived complete, and files left out with the reason."""

    photos: List[Path]
    skipped: List[Tuple[Path, str]]


def is_temporary(path: Path) -> bool:
    """Names a downlink or copier writes before the file is complete, and hidden files."""
    name = path.name.lower()
    return name.startswith(".") or name.startswith("~") or name.endswith(TEMPORARY_SUFFIXES)


def fingerprint(path: Path) -> str:
    """Size plus hash of the first and last 64 KiB: the same photo re-sent under another name."""
    size = path.stat().st_size
    h = hashlib.blake2b(digest_size=16)
    with open(path, "rb") as fh:
        h.update(fh.read(HASH_BYTES))
        if size > HASH_BYTES:
            fh.seek(max(HASH_BYTES, size - HASH_BYTES))
            h.update(fh.read(HASH_BYTES))
    return f"{size}:{h.hexdigest()}"


@dataclass
class FolderWatcher:
    """Polls `folder`; a file is delivered once its size and mtime have not changed for `stable_s` seconds.

    State is explicit (this object), so one watcher serves one run and a test can drive `poll(now)`."""

    folder: Path
    stable_s: float = 0.5
    _pending: Dict[str, Tuple[int, int, float]] = field(default_factory=dict)  # name -> (size, mtime_ns, since)
    _done: Dict[str, Tuple[int, int]] = field(default_factory=dict)  # name -> (size, mtime_ns) when delivered
    _prints: Dict[str, str] = field(default_factory=dict)  # fingerprint -> name of the photo first received

    def __post_init__(self) -> None:
        self.folder = Path(self.folder)
        if not self.folder.is_dir():
            raise InputError(f"photo folder not found: {self.folder}")

    def poll(self, now: Optional[float] = None) -> Arrivals:
        """Files that have become complete since the last poll, in arrival (modification time) order."""
        now = time.monotonic() if now is None else now
        photos: List[Path] = []
        skipped: List[Tuple[Path, str]] = []
        stable: List[Tuple[int, str, Path]] = []
        for path in sorted(self.folder.iterdir()):
            if is_temporary(path) or not path.is_file():
                continue
            try:
                st = path.stat()
            except FileNotFoundError:  # renamed or removed between listing and stat
                continue
            key = (st.st_size, st.st_mtime_ns)
            if self._done.get(path.name) == key:
                continue
            if path.name in self._done:
                self._done[path.name] = key
                skipped.append((path, "rewritten after it was received: the first delivery is kept"))
                continue
            size, mtime, since = self._pending.get(path.name, (-1, -1, now))
            if (size, mtime) != key:
                self._pending[path.name] = (*key, now)
                if self.stable_s > 0:
                    continue
            elif now - since < self.stable_s:
                continue
            del self._pending[path.name]
            self._done[path.name] = key
            stable.append((st.st_mtime_ns, path.name, path))
        for _, _, path in sorted(stable):  # in arrival order: the first of two copies is the original
            reason = self._reason(path)
            if reason:
                skipped.append((path, reason))
            else:
                photos.append(path)
        for path, reason in skipped:
            log.warning("%s skipped: %s", path.name, reason)
        return Arrivals(photos, skipped)

    def _reason(self, path: Path) -> str:
        """Why a complete file is not a new photo ('' when it is)."""
        if path.suffix.lower() not in IMAGE_SUFFIXES:
            return f"not a photo (suffix {path.suffix or 'none'}; JPEG/TIFF/PNG expected)"
        if path.stat().st_size == 0:
            return ""  # the survey reader gives the reason (empty file), as in the batch run
        try:
            key = fingerprint(path)
        except OSError as exc:
            return f"cannot be read ({exc})"
        first = self._prints.setdefault(key, path.name)
        return f"duplicate of {first} (same size and content)" if first != path.name else ""

    @property
    def pending(self) -> int:
        """Files seen but not yet stable."""
        return len(self._pending)
