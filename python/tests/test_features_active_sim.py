"""mop.features, mop.segment, mop.active and mop.sim: properties checked independently of mop
(normalisation, determinism under a seed, numpy recomputations, an environment written here)."""

import math

import numpy as np
import pytest

import mop
from conftest import data, egl_or_skip


def candidate_view(path="learn28.pcd"):
    """The largest table-top candidate of a real cloud as an object view (numpy only)."""
    c = mop.io.read_pcd(data("mosd", "learn", path))
    cand = mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"])[0]
    x, y, w, h = cand["image_box"]
    mask = np.zeros(640 * 480, np.uint8)
    mask[cand["points"]] = 255
    mask = mask.reshape(480, 640)[y:y + h, x:x + w].copy()
    color = c["rgb"].reshape(480, 640, 3)[y:y + h, x:x + w].copy()
    points = c["xyz"].reshape(480, 640, 3)[y:y + h, x:x + w].copy()
    camera = dict(fx=525.0, fy=525.0, cx=319.5 - x, cy=239.5 - y, width=w, height=h)
    return dict(color=color, points=points, mask=mask, camera=camera, seed=4)


def test_eight_descriptors_on_a_real_candidate():
    names = mop.features.names()
    assert len(names) == 8
    view = candidate_view()
    out = mop.features.compute(view)
    assert list(out) == names
    for n, v in out.items():
        assert v.dtype == np.float32 and v.size > 0 and np.isfinite(v).all(), n
    # normalised histograms (docs/features.md)
    assert out["color"].sum() == pytest.approx(1.0, abs=1e-4)
    assert out["d2"].sum() == pytest.approx(1.0, abs=1e-4)
    # the same seed gives the same values; D2 samples at random so another seed differs
    again = mop.features.compute(view, names=["d2", "phog"])
    np.testing.assert_array_equal(again["d2"], out["d2"])
    np.testing.assert_array_equal(again["phog"], out["phog"])
    other = mop.features.compute(dict(view, seed=5), names=["d2"])
    assert not np.array_equal(other["d2"], out["d2"])


def test_descriptor_options_and_errors():
    view = candidate_view()
    small = mop.features.compute(view, names=["color"], options={"color": {"bins": 5}})
    assert small["color"].shape == (25,)
    with pytest.raises(mop.Error, match="nosuch"):
        mop.features.compute(view, names=["nosuch"])
    with pytest.raises(mop.InvalidArgument, match="view\\['points'\\]"):
        mop.features.compute(dict(view, points=view["points"][..., :2]))
    with pytest.raises(mop.InvalidArgument, match="missing key 'camera'"):
        mop.features.compute({k: v for k, v in view.items() if k != "camera"})


class BoxWorld(mop.active.Environment):
    """An in-hand world written in Python: object k shows colour pattern k, the observation is
    a one-hot-ish histogram of the face in view (4 faces around the azimuth) plus noise."""

    def __init__(self, patterns, noise=0.02):
        super().__init__()
        self.patterns = np.asarray(patterns, np.int64)
        self.noise = noise
        self.v = mop.active.Viewpoint(1.0, math.radians(200))
        self.object = 0
        self.rng = np.random.default_rng(0)

    def object_count(self):
        return len(self.patterns)

    def reset(self, object, seed):
        self.object = object
        self.rng = np.random.default_rng(seed)
        r = self.reachable()
        self.v = mop.active.Viewpoint(self.rng.uniform(r.theta_min, r.theta_max),
                                      self.rng.uniform(r.phi_min, r.phi_max))

    def measured_viewpoint(self):
        return self.v

    def observe(self):
        face = int(((self.v.phi % (2 * math.pi)) / (math.pi / 2))) % 4
        z = np.zeros(8, np.float32)
        z[self.patterns[self.object][face]] = 1.0
        z += self.rng.normal(0, self.noise, 8).astype(np.float32)
        return np.clip(z, 0, None)

    def move_to(self, target):
        r = self.reachable()
        self.v = mop.active.Viewpoint(min(max(target.theta, r.theta_min), r.theta_max),
                                      min(max(target.phi, r.phi_min), r.phi_max))

    def reachable(self):
        return mop.active.ViewRegion(0.3, 1.5, math.radians(100), math.radians(340))


# Faces (colour index per quarter of the azimuth): objects 0 and 1 share the faces seen at
# 100-180 deg, so the first view may not decide; turning the object does.
PATTERNS = [[0, 1, 2, 3], [0, 1, 4, 5], [6, 7, 2, 3]]


def test_particle_filter_and_planner_with_a_python_environment():
    env = BoxWorld(PATTERNS)
    memory = mop.active.learn(env, ["a", "b", "c"], views=60, seed=3)
    assert memory.names == ["a", "b", "c"] and memory.keyframes >= 3
    rec = mop.active.Recognizer(memory, region=env.reachable(), seed=2)
    right = 0
    for obj in range(3):
        for trial in range(3):
            steps = mop.active.run_trial(rec, env, obj, iterations=5, seed=10 * obj + trial)
            assert len(steps) == 6
            for s in steps:
                assert s["probabilities"].sum() == pytest.approx(1.0, abs=1e-6)
            right += steps[-1]["decision"] == obj
    assert right >= 8, right


def test_recognizer_steps_by_hand():
    env = BoxWorld(PATTERNS)
    memory = mop.active.learn(env, ["a", "b", "c"], views=60, seed=3)
    rec = mop.active.Recognizer(memory, region=env.reachable(), seed=1)
    with pytest.raises(mop.InvalidArgument, match="start"):
        rec.plan(env.measured_viewpoint())
    env.reset(2, 7)
    rec.start(env.observe())
    for _ in range(4):
        here = env.measured_viewpoint()
        a = rec.plan(here)
        assert env.reachable().contains(a["target"])
        env.move_to(a["target"])
        now = env.measured_viewpoint()
        rec.update(now.theta - here.theta, now.phi - here.phi, env.observe())
    assert rec.names[rec.decision] == "c"
    assert rec.probabilities[2] > 0.8
    with pytest.raises(mop.InvalidArgument, match="z: expected a 1-D"):
        rec.update(0.0, 0.0, np.zeros((2, 4), np.float32))


def test_environment_errors_reach_python():
    class Broken(BoxWorld):
        def observe(self):
            raise RuntimeError("sensor unplugged")

    with pytest.raises(RuntimeError, match="sensor unplugged"):
        mop.active.learn(Broken(PATTERNS), ["a", "b", "c"], views=10)

    class Missing(mop.active.Environment):
        pass

    with pytest.raises(mop.InvalidArgument, match="is not implemented"):
        mop.active.learn(Missing(), ["a"], views=10)


def test_inhand_rig_renders_and_segmenter_finds_the_object():
    rig = egl_or_skip()
    assert len(rig.objects) >= 2
    q = rig.home_pose()
    v = rig.render(q, seed=3)
    h, w = v["color"].shape[:2]
    assert (w, h) == (v["camera"]["width"], v["camera"]["height"])
    assert int((v["mask"] > 0).sum()) == v["object_pixels"] > 0
    np.testing.assert_array_equal(v["q"], q)
    # the segmenter, given the box around the hand, finds the object's pixels
    T = np.linalg.inv(v["T_camera_in_root"]) @ v["T_hand_in_root"]
    seg = mop.segment.inhand(v["color"], v["camera"], T, [0.16, 0.16, 0.16],
                             right=v["second_color"], baseline=0.068, self_mask=v["robot_mask"])
    assert seg["ok"], seg["message"]
    a, b = seg["mask"] > 0, v["mask"] > 0
    assert (a & b).sum() / (a | b).sum() > 0.5
    with pytest.raises(mop.InvalidArgument, match="joints given"):
        rig.render(q[:-1])


def test_tabletop_rig_labels_match_its_objects():
    try:
        rig = mop.sim.TableTopRig("boxes")
        s = rig.render(0, seed=2)
    except mop.UnavailableError as e:
        pytest.skip("no EGL renderer: %s" % e)
    assert (s["width"], s["height"]) == (640, 480)
    for o in s["objects"]:
        assert int((s["label"] == o["label"]).sum()) == o["points"]
    cands = mop.scene.segment(s["xyz"], s["rgb"], s["width"], s["height"])
    assert abs(len(cands) - len(s["objects"])) <= 1


def test_sim_environment_is_an_environment():
    try:
        env = mop.active.SimEnvironment("office8", segment=False)
    except mop.UnavailableError as e:
        pytest.skip("no EGL renderer: %s" % e)
    assert isinstance(env, mop.active.Environment)
    env.reset(1, 5)
    z = env.observe()
    assert z.ndim == 1 and np.isfinite(z).all()
    assert np.linalg.norm(z) == pytest.approx(1.0, abs=1e-3)  # sqrt histogram: unit norm
