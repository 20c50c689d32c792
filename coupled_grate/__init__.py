"""coupled_grate: solid fuel on a grate, from bed motion to the furnace above it."""
from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("coupled_grate")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+source"
