"""Name -> factory tables for every user choice, with an availability check.

One table per choice feeds both the Processing enums (``names()``, ``available()``) and the
dispatch (``get()``), so the two can never disagree. ``FEATURES`` is the one feature registry:
the mosaic, navigation and auto-GCP stages all build their OpenCV detectors from it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Dict, Generic, Iterator, Optional, Tuple, TypeVar

import numpy as np

from .errors import InputError, MissingDependencyError

T = TypeVar("T")


@dataclass(frozen=True)
class Choice(Generic[T]):
    """One entry: its value, and a check returning '' when usable here or the reason it is not."""

    name: str
    value: T
    check: Callable[[], str] = lambda: ""
    help: str = ""


@dataclass
class Registry(Generic[T]):
    """An ordered table of choices for one parameter (`what` names it in messages)."""

    what: str
    default: str
    entries: Dict[str, Choice[T]] = field(default_factory=dict)

    def add(self, name: str, value: T, check: Callable[[], str] = lambda: "", help: str = "") -> None:
        self.entries[name] = Choice(name, value, check, help)

    def names(self) -> Tuple[str, ...]:
        """Every name, available or not (stable order: Processing enums index into it)."""
        return tuple(self.entries)

    def available(self) -> Tuple[str, ...]:
        """Names usable in this Python."""
        return tuple(n for n, c in self.entries.items() if not c.check())

    def __contains__(self, name: object) -> bool:
        return name in self.entries

    def __iter__(self) -> Iterator[str]:
        return iter(self.entries)

    def validate(self, name: str) -> str:
        """`name` if known and available; InputError or MissingDependencyError saying what to choose."""
        if name not in self.entries:
            raise InputError(f"unknown {self.what} {name!r}; choose one of {', '.join(self.entries)}")
        why = self.entries[name].check()
        if why:
            raise MissingDependencyError(f"{self.what} {name!r} is not available here: {why}; "
                                         f"choose one of {', '.join(self.available())}")
        return name

    def get(self, name: str) -> T:
        """The value registered under an available `name`."""
        return self.entries[self.validate(name)].value


@dataclass(frozen=True)
class FeatureKind:
    """An OpenCV detector/descriptor: a factory taking (max keypoints, options), the descriptor norm
    name, whether descriptors are binary, a typical match-distance threshold for that norm, and the
    detector's own bias of keypoint positions (px, both axes; see `points`). `threshold` names the
    option (in `options`) that sets how strong a corner must be, lowered for low-texture photos."""

    factory: str
    norm: str
    binary: bool
    max_distance: float
    options: Tuple[Tuple[str, object], ...] = ()
    count_option: Optional[str] = "nfeatures"
    position_bias: float = 0.0
    threshold: Optional[str] = None

    def create(self, max_keypoints: int, **options):
        """The OpenCV detector, with `max_keypoints` (where the detector takes it) and overrides."""
        import cv2

        kwargs = dict(self.options)
        if self.count_option:
            kwargs[self.count_option] = int(max_keypoints)
        kwargs.update(options)
        return getattr(cv2, self.factory)(**kwargs)

    def lowered(self, times: int) -> dict:
        """The detector options with the strength threshold halved `times` times (empty without one)."""
        if not self.threshold or not times:
            return {}
        start = dict(self.options)[self.threshold]
        value = start * 0.5 ** times
        return {self.threshold: max(1, int(value)) if isinstance(start, int) else value}

    def points(self, keypoints) -> np.ndarray:
        """Keypoint positions (N, 2) in pixel-centre coordinates, float64, the detector's bias removed.

        OpenCV's SIFT doubles the image first (octave -1, bilinear) and halves the positions found
        there, which puts every keypoint a quarter pixel right of and below the feature on both
        OpenCV 4 and 5. Between frames of one heading that cancels; between opposite flight lines,
        or against a north-up reference map, it does not.
        """
        import cv2

        if not keypoints:
            return np.zeros((0, 2))
        return cv2.KeyPoint_convert(keypoints).astype(np.float64) - self.position_bias

    @property
    def cv_norm(self) -> int:
        import cv2

        return getattr(cv2, self.norm)


def _has_cv(factory: str) -> Callable[[], str]:
    def check() -> str:
        import cv2

        if hasattr(cv2, factory):
            return ""
        return f"this OpenCV build ({cv2.__version__}) has no cv2.{factory} (OpenCV 5 moved AKAZE to contrib)"
    return check


FEATURES: Registry[FeatureKind] = Registry("feature method", "sift")
FEATURES.add("sift", FeatureKind("SIFT_create", "NORM_L2", False, 300.0, (("contrastThreshold", 0.04),),
                                 position_bias=0.25, threshold="contrastThreshold"), _has_cv("SIFT_create"),
             "SIFT (papers 000, 004): scale and rotation invariant, the most accurate")
FEATURES.add("orb", FeatureKind("ORB_create", "NORM_HAMMING", True, 64.0, (("fastThreshold", 10),),
                                threshold="fastThreshold"),
             _has_cv("ORB_create"), "ORB (paper 003): binary, fastest")
FEATURES.add("akaze", FeatureKind("AKAZE_create", "NORM_HAMMING", True, 120.0, (("threshold", 0.0005),),
                                  count_option=None, threshold="threshold"),
             _has_cv("AKAZE_create"), "AKAZE: binary, nonlinear scale space (missing in OpenCV 5 wheels)")


def detector(method: str, max_keypoints: int, **options):
    """The OpenCV detector for `method`, checked for availability first."""
    return FEATURES.get(method).create(max_keypoints, **options)
