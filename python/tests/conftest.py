"""Shared paths of the Python tests: the real data in ../shared/data (tests that need it skip
with a message when it is absent) and the mop CLI built alongside (an independent path to the
same library, through files and JSON instead of numpy arrays)."""

import json
import os
import subprocess

import pytest

SHARED = os.environ.get("MOP_SHARED_DIR",
                        os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared"))
DATA = os.path.join(SHARED, "data")
MOP = os.environ.get("MOP_CLI", "mop")
TMP = os.environ.get("MOP_TEST_TMP", "/tmp")


def data(*parts):
    p = os.path.join(DATA, *parts)
    if not os.path.exists(p):
        pytest.skip("%s not found: ../shared/data is absent" % p)
    return p


def mop_json(*args):
    r = subprocess.run([MOP, "-q"] + list(args) + ["--json"], check=True, capture_output=True,
                       text=True)
    return json.loads(r.stdout)


def egl_or_skip():
    import mop
    try:
        return mop.sim.InHandRig("office8")
    except mop.UnavailableError as e:
        pytest.skip("no EGL renderer: %s" % e)
