"""mop: multimodal object perception for robots.

Python bindings of the mop C++ library (numpy arrays in and out). Submodules:
io (clouds, Kinect frames), scene (table-top segmentation), features (fusion and the eight
descriptors), classify (the composite classifier), segment (in-hand segmentation), active
(particle filter and planner, with environments written in Python), sim (the simulator's rigs).
Errors are mop.Error subclasses carrying mop's message.
"""

import sys as _sys

from . import _mop
from ._mop import (Error, IoError, DataError, InvalidArgument, UnavailableError,  # noqa: F401
                   __version__)

io = _mop.io
scene = _mop.scene
features = _mop.features
classify = _mop.classify
segment = _mop.segment
active = _mop.active
sim = _mop.sim

# `import mop.io` / `from mop.scene import segment` work as for ordinary submodules.
for _name in ("io", "scene", "features", "classify", "segment", "active", "sim"):
    _sys.modules[__name__ + "." + _name] = getattr(_mop, _name)

