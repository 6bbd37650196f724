"""swarmmap: reproduce and extend Billard, Ijspeert & Martinoli's adaptive multi-robot exploration.

Three backends answer the same questions: ``analytic`` (the paper's equations, section 3),
``event`` (a simpy discrete-event simulation) and ``sensor`` (a pymunk sensor-level simulation).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("swarmmap")
except PackageNotFoundError:  # running from a source tree without an install
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
