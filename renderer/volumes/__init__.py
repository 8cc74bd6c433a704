"""Volumes (chapter 8): fields of values over space that heterogeneous media read σ_t and the
albedo from."""
from .base import Volume
from .constvolume import ConstVolume
from .gridvolume import GridVolume, read_vol, write_vol

__all__ = ["Volume", "ConstVolume", "GridVolume", "read_vol", "write_vol"]
