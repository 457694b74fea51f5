"""One exception hierarchy for the core; the processing layer maps it to QgsProcessingException."""


class UavMosaicError(Exception):
    """Base class of every error the core raises on purpose."""


class InputError(UavMosaicError, ValueError):
    """A parameter or input file is unusable; the message names it and the problem."""


class FileFormatError(UavMosaicError, OSError):
    """A file exists but cannot be read as the expected format."""


class MissingDependencyError(UavMosaicError, ImportError):
    """An optional library needed for this operation is not installed."""


class CancelledError(UavMosaicError):
    """The user cancelled the run; partial outputs have been removed."""


class RegistrationError(UavMosaicError):
    """Images could not be registered (too few matches, degenerate geometry)."""
