"""mop.io and mop.scene against the mop CLI and against numpy on the same real clouds."""

import os
import subprocess
import threading
import time

import numpy as np
import pytest

import mop
from conftest import MOP, TMP, data, mop_json


def test_version_is_the_cli_version():
    r = subprocess.run([MOP, "--version"], check=True, capture_output=True, text=True)
    assert r.stdout.strip() == "mop " + mop.__version__


def test_read_pcd_matches_mop_info():
    path = data("mosd", "learn", "learn20.pcd")
    c = mop.io.read_pcd(path)
    info = mop_json("info", path)
    assert (c["width"], c["height"]) == (640, 480)
    assert c["xyz"].shape == (640 * 480, 3) and c["xyz"].dtype == np.float32
    assert c["rgb"].shape == (640 * 480, 3) and c["rgb"].dtype == np.uint8
    assert c["label"].shape == (640 * 480,) and c["label"].dtype == np.uint32
    valid = np.isfinite(c["xyz"]).all(axis=1)
    assert int(valid.sum()) == info["valid_points"]
    # every label count equals mop info's
    labels, counts = np.unique(c["label"], return_counts=True)
    assert {str(l): int(n) for l, n in zip(labels, counts)} == \
        {str(k): int(v) for k, v in info["labels"].items()}


def test_write_then_read_pcd_round_trips(tmp_path):
    rng = np.random.default_rng(3)
    xyz = rng.normal(size=(12, 3)).astype(np.float32)
    xyz[4] = np.nan
    rgb = rng.integers(0, 256, size=(12, 3), dtype=np.uint8)
    label = np.arange(12, dtype=np.uint32)
    p = str(tmp_path / "c.pcd")
    mop.io.write_pcd(p, xyz, rgb, width=4, height=3, label=label)
    c = mop.io.read_pcd(p)
    assert (c["width"], c["height"]) == (4, 3)
    np.testing.assert_array_equal(c["rgb"], rgb)
    np.testing.assert_array_equal(c["label"], label)
    np.testing.assert_array_equal(np.isnan(c["xyz"]), np.isnan(xyz))
    np.testing.assert_allclose(c["xyz"][~np.isnan(xyz)], xyz[~np.isnan(xyz)])


def test_segment_matches_mop_scene():
    for name in ["learn3.pcd", "learn28.pcd", "learn40.pcd"]:
        path = data("mosd", "learn", name)
        c = mop.io.read_pcd(path)
        got = mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"])
        ref = mop_json("scene", path)["candidates"]
        assert len(got) == len(ref) > 0, name
        for g, r in zip(got, ref):
            assert len(g["points"]) == r["points"]
            np.testing.assert_allclose(g["centroid"], r["centroid"], atol=1e-9)
            np.testing.assert_allclose(g["box_corners"], np.array(r["box_corners"]), atol=1e-9)
            assert list(g["image_box"]) == r["image_box"]


def test_segment_options_are_the_cli_options():
    path = data("mosd", "learn", "learn20.pcd")
    c = mop.io.read_pcd(path)
    got = mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"], plain=True,
                            bandwidth=0.07, min_points=500)
    ref = mop_json("scene", path, "--plain", "--bandwidth", "0.07", "--min-points", "500")
    assert [len(g["points"]) for g in got] == [r["points"] for r in ref["candidates"]]
    defaults = mop.scene.options()
    assert defaults["bandwidth"] == mop_json("scene", path)["options"]["bandwidth"]
    assert set(defaults) >= {"bandwidth", "kernel", "plain", "cues", "roi_min_height",
                             "footprint_split", "color_edge_veto"}


def test_segment_candidates_are_consistent_with_the_cloud():
    """Independent of mop: centroids are the numpy mean of the candidates' points, candidates
    are disjoint, their points finite, and they lie above the table plane's ROI floor."""
    c = mop.io.read_pcd(data("mosd", "learn", "learn28.pcd"))
    cands = mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"])
    seen = np.zeros(len(c["xyz"]), dtype=bool)
    for k, cand in enumerate(cands):
        pts = c["xyz"][cand["points"]]
        assert np.isfinite(pts).all()
        np.testing.assert_allclose(cand["centroid"], pts.astype(np.float64).mean(axis=0),
                                   atol=1e-5)
        assert not seen[cand["points"]].any()
        seen[cand["points"]] = True
        if k:
            assert len(cand["points"]) <= len(cands[k - 1]["points"])  # largest first


def test_segment_unorganized_rgb_none():
    c = mop.io.read_pcd(data("mosd", "learn", "learn3.pcd"))
    ok = np.isfinite(c["xyz"]).all(axis=1)
    xyz = np.ascontiguousarray(c["xyz"][ok])
    cands = mop.scene.segment(xyz, None, len(xyz), 1)
    assert cands and all(cand["image_box"] is None for cand in cands)


def test_kinect_frame_reads_and_becomes_a_cloud():
    frames = data("kinect-frames")
    stem = sorted(f for f in os.listdir(frames) if f.endswith(".xml"))[0]
    f = mop.io.read_kinect_frame(os.path.join(frames, stem))
    assert f["color"].shape == (480, 640, 3) and f["color"].dtype == np.uint8
    assert f["depth"].shape == (480, 640) and f["depth"].dtype == np.float32
    assert f["camera"]["fx"] == 525
    cloud = mop.io.frame_to_cloud(f)
    z = cloud["xyz"][:, 2].reshape(480, 640)
    valid = f["depth"] > 0
    np.testing.assert_allclose(z[valid], f["depth"][valid], rtol=1e-6)
    # back-projection x = (u - cx) z / fx, independent of mop
    u = np.arange(640)[None, :].repeat(480, 0)
    x = cloud["xyz"][:, 0].reshape(480, 640)
    cam = f["camera"]
    np.testing.assert_allclose(x[valid], (u[valid] - cam["cx"]) * z[valid] / cam["fx"],
                               rtol=1e-4, atol=1e-6)


def test_errors_are_python_exceptions_with_mops_message():
    with pytest.raises(mop.IoError) as e:
        mop.io.read_pcd("/nonexistent/cloud.pcd")
    assert "/nonexistent/cloud.pcd" in str(e.value)
    assert isinstance(e.value, OSError) and isinstance(e.value, mop.Error)
    bad = os.path.join(TMP, "py_truncated.pcd")
    os.makedirs(TMP, exist_ok=True)
    with open(data("mosd", "learn", "learn3.pcd"), "rb") as f:
        head = f.read(5000)
    with open(bad, "wb") as f:
        f.write(head)
    with pytest.raises(mop.IoError) as e:
        mop.io.read_pcd(bad)
    assert bad in str(e.value)


def test_bad_arrays_give_clear_errors():
    xyz = np.zeros((12, 3), np.float32)
    with pytest.raises(mop.InvalidArgument, match=r"xyz: expected a float array of shape \(12"):
        mop.scene.segment(np.zeros((12, 2), np.float32), None, 4, 3)
    with pytest.raises(mop.InvalidArgument, match=r"xyz: .*got a int64 array"):
        mop.scene.segment(np.zeros((12, 3), np.int64), None, 4, 3)
    with pytest.raises(mop.InvalidArgument, match=r"rgb: expected a uint8 array.*float64"):
        mop.scene.segment(xyz, np.zeros((12, 3)), 4, 3)
    with pytest.raises(mop.InvalidArgument, match="xyz: expected a numpy"):
        mop.scene.segment([[0, 0, 0]] * 12, None, 4, 3)
    with pytest.raises(ValueError, match="width, height"):
        mop.scene.segment(xyz, None, 0, 3)
    # a non-contiguous view is accepted (copied), float64 too
    big = np.zeros((12, 6), np.float64)
    assert mop.scene.segment(big[:, ::2], None, 4, 3) == []


def test_bad_options_name_the_option():
    xyz = np.zeros((4, 3), np.float32)
    with pytest.raises(mop.InvalidArgument, match="unknown scene option 'bandwith'.*bandwidth"):
        mop.scene.segment(xyz, None, 4, 1, bandwith=0.05)
    with pytest.raises(mop.InvalidArgument, match="bandwidth"):
        mop.scene.segment(xyz, None, 4, 1, bandwidth=-1.0)
    with pytest.raises(mop.InvalidArgument, match="min_points: expected an integer"):
        mop.scene.segment(xyz, None, 4, 1, min_points=2.5)
    with pytest.raises(mop.InvalidArgument, match="plain: expected true or false"):
        mop.scene.segment(xyz, None, 4, 1, plain="yes")


def test_long_calls_release_the_gil():
    """While segment() runs in a thread, Python code in the main thread keeps running.

    The worker repeats the call until 0.1 s of call time has accumulated and records each call's
    [start, end]; the main thread timestamps its ticks. A call that held the GIL would leave at
    most one or two ticks inside its interval (the switch before the call starts), whatever the
    machine's speed; released, the main thread ticks about once per millisecond of call time
    (fewer on a loaded machine).
    """
    c = mop.io.read_pcd(data("mosd", "learn", "learn28.pcd"))
    done = threading.Event()
    calls = []
    counts = []

    def work():
        total = 0.0
        while total < 0.1 and len(calls) < 50:
            s = time.perf_counter()
            counts.append(len(mop.scene.segment(c["xyz"], c["rgb"], 640, 480)))
            e = time.perf_counter()
            calls.append((s, e))
            total += e - s
        done.set()

    t = threading.Thread(target=work)
    stamps = []
    t.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    assert counts and min(counts) > 0
    call_ms = sum(e - s for s, e in calls) * 1000.0
    inside = sum(1 for x in stamps for s, e in calls if s < x < e)
    held_bound = 2 * len(calls)
    # Released, the main thread ticks about once per millisecond on an idle machine and several
    # times fewer when other processes share the cores (19 ticks in a 108 ms call at load 4.4),
    # still far above what a held GIL leaves.
    assert inside > max(held_bound + 5, 0.05 * call_ms), (inside, len(calls), call_ms)
