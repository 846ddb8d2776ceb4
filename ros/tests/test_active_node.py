"""mop_active_node driven from the rendered rig through a real master, against `mop active
recognize --json` (the same trial run in process by the library)."""

import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

from conftest import BIN, MOP, TMP, clean_env, wait_for

SET, OBJECTS, VIEWS = "boxes24", 3, 20  # quick: three distinct boxes, 20 exploration views
ITERATIONS = 5  # views after the first one
SEED = 3


@pytest.fixture(scope="module")
def memory():
    """A small object memory of the rig, learned by the CLI."""
    path = os.path.join(TMP, "ros_active_memory.json")
    subprocess.run([MOP, "-q", "active", "learn", "--world", "sim", "--set", SET, "--objects",
                    str(OBJECTS), "--views", str(VIEWS), "--out", path], check=True)
    return path


def recognize_in_process(memory, obj):
    """The reference: the library's runTrial on the same world, object and seed."""
    r = subprocess.run([MOP, "-q", "active", "recognize", memory, "--world", "sim", "--set", SET,
                        "--objects", str(OBJECTS), "--object", obj, "--iterations",
                        str(ITERATIONS), "--trial-seed", str(SEED), "--json"],
                       check=True, capture_output=True, text=True)
    return json.loads(r.stdout)


class Outputs:
    """What the node publishes, in arrival order."""

    def __init__(self, node_name):
        import rospy
        from geometry_msgs.msg import Vector3Stamped
        from std_msgs.msg import Float64MultiArray, String
        self.lock = threading.Lock()
        self.probabilities, self.views, self.decisions, self.names = [], [], [], None
        self.subs = [
            rospy.Subscriber(node_name + "/probabilities", Float64MultiArray,
                             lambda m: self._add(self.probabilities, m), queue_size=50),
            rospy.Subscriber(node_name + "/next_viewpoint", Vector3Stamped,
                             lambda m: self._add(self.views, m), queue_size=50),
            rospy.Subscriber(node_name + "/decision", String,
                             lambda m: self._add(self.decisions, m.data), queue_size=50),
            rospy.Subscriber(node_name + "/object_names", String, self._on_names, queue_size=1),
        ]

    def _add(self, where, m):
        with self.lock:
            where.append(m)

    def _on_names(self, m):
        self.names = m.data.splitlines()

    def counts(self):
        with self.lock:
            return len(self.probabilities), len(self.views), len(self.decisions)

    def close(self):
        for s in self.subs:
            s.unregister()


class Rig:
    """The robot side: the rendered rig holding one object, publishing what its eye sees (image
    and the segmenter's mask) and its encoder readings, and turning the object where told."""

    def __init__(self, obj_index):
        import mop
        import rospy
        from sensor_msgs.msg import Image, JointState
        self.env = mop.active.SimEnvironment(set=SET, objects=OBJECTS)
        self.env.reset(obj_index, mop.active.derive_seed(SEED, 1))
        self.pubs = {
            "image": rospy.Publisher("/mop_test/eye/image", Image, queue_size=5),
            "mask": rospy.Publisher("/mop_test/eye/mask", Image, queue_size=5),
            "joints": rospy.Publisher("/mop_test/joint_states", JointState, queue_size=5),
        }
        self.t = 100.0

    def connected(self):
        return all(p.get_num_connections() > 0 for p in self.pubs.values())

    def publish_view(self):
        """Observes (renders + segments) the current view and publishes it; returns the
        observation and the stamp."""
        import rospy
        from sensor_msgs.msg import Image, JointState
        z = self.env.observe()
        rgb, mask, q = self.env.last_image(), self.env.last_mask(), self.env.joints()
        self.t += 1.0
        stamp = rospy.Time.from_sec(self.t)
        js = JointState()
        js.header.stamp = stamp
        js.position = [float(v) for v in q]  # chain order (no names)
        self.pubs["joints"].publish(js)
        for key, arr, enc in [("mask", mask, "mono8"), ("image", rgb, "rgb8")]:
            m = Image()
            m.header.stamp = stamp
            m.height, m.width = arr.shape[:2]
            m.encoding = enc
            m.step = m.width * (3 if enc == "rgb8" else 1)
            m.data = np.ascontiguousarray(arr, dtype=np.uint8).tobytes()
            self.pubs[key].publish(m)
        return z, stamp

    def close(self):
        for p in self.pubs.values():
            p.unregister()


def drive(node, out, rig, steps):
    """`steps` views: publish, wait for the node's step, turn the object to its next view."""
    import mop
    done = out.counts()[0]
    measured = []
    for i in range(steps):
        measured.append(rig.env.measured_viewpoint())
        _, stamp = rig.publish_view()
        wait_for(lambda: min(out.counts()) >= done + i + 1, 60,
                 "step %d of the node (log:\n%s)" % (i, node.output()))
        view = out.views[done + i]
        assert view.header.stamp == stamp
        rig.env.move_to(mop.active.Viewpoint(view.vector.x, view.vector.y))
    return measured


def start_active(start_node, memory, name, offset, extra=()):
    node = start_node(["_memory:=" + memory, "_seed:=%d" % SEED, "_object_offset:=%r" % offset,
                       "image:=/mop_test/eye/image", "mask:=/mop_test/eye/mask",
                       "joint_states:=/mop_test/joint_states"] + list(extra),
                      name=name, exe="mop_active_node")
    return node


@pytest.mark.parametrize("obj_index", [1])
def test_active_node_matches_in_process_recognition(start_node, memory, obj_index):
    """The node's probabilities after every view equal those of the same trial in process
    (`mop active recognize`, same seed and world); the held object ends up the most probable;
    ~reset starts over; SIGINT ends the node cleanly."""
    import rospy
    from std_srvs.srv import Empty
    import mop
    names = mop.active.ObjectMemory.load(memory).names
    obj = names[obj_index]
    ref = recognize_in_process(memory, obj)
    rig = Rig(obj_index)
    node = start_active(start_node, memory, "mop_active", rig.env.object_offset())
    out = Outputs(node.name)
    wait_for(lambda: rig.connected() and out.names is not None, 60,
             "the node's topics (log:\n%s)" % node.output())
    assert out.names == names
    measured = drive(node, out, rig, ITERATIONS + 1)

    assert len(ref["steps"]) == ITERATIONS + 1
    for i, step in enumerate(ref["steps"]):
        # The rig went through the trial's viewpoints: the node's plans are the trial's.
        assert measured[i].theta == pytest.approx(np.radians(step["theta_deg"]), abs=1e-9)
        assert measured[i].phi == pytest.approx(np.radians(step["phi_deg"]), abs=1e-9)
        p = out.probabilities[i]
        assert p.layout.dim[0].label == "objects" and p.layout.dim[0].size == len(names)
        assert list(p.data) == pytest.approx([step["probabilities"][n] for n in names], abs=1e-9)
        assert out.decisions[i] == step["decision"]
    final = np.array(out.probabilities[-1].data)
    assert names[int(np.argmax(final))] == obj, "final belief %s" % final

    # ~reset: a new object (here the same one again from its first view) starts a new filter.
    rospy.wait_for_service(node.name + "/reset", 30)
    rospy.ServiceProxy(node.name + "/reset", Empty)()
    rig.env.reset(obj_index, mop.active.derive_seed(SEED, 1))
    drive(node, out, rig, 2)
    for i in range(2):
        assert list(out.probabilities[ITERATIONS + 1 + i].data) == pytest.approx(
            [ref["steps"][i]["probabilities"][n] for n in names], abs=1e-9)

    out.close()
    rig.close()
    assert node.stop() == 0, "the node did not exit cleanly on SIGINT:\n" + node.output()
    log = node.output()
    assert "view 1:" in log and " ms (filter " in log


def run_node(master, name, *params):
    """The node run to its end (each test its own name: `_param:=` values stay on the master)."""
    return subprocess.run([os.path.join(BIN, "mop_active_node"),
                           "__master:=http://127.0.0.1:%d" % master, "__name:=" + name] +
                          list(params), env=clean_env(), capture_output=True, text=True,
                          timeout=60)


def test_active_node_rejects_a_missing_memory(master):
    r = run_node(master, "mop_active_missing", "_memory:=/nonexistent/objects.json")
    assert r.returncode != 0
    assert "/nonexistent/objects.json" in r.stdout + r.stderr


def test_active_node_rejects_a_broken_memory(master):
    bad = os.path.join(TMP, "ros_active_broken.json")
    with open(bad, "w") as f:
        f.write('{"format": "mop-object-memory", "objects": 3}')
    r = run_node(master, "mop_active_broken", "_memory:=" + bad)
    assert r.returncode != 0
    assert bad in r.stdout + r.stderr


def test_active_node_requires_a_memory(master):
    r = run_node(master, "mop_active_nomemory")
    assert r.returncode == 2
    assert "~memory" in r.stdout + r.stderr


def test_active_node_rejects_a_bad_option(master, memory):
    r = run_node(master, "mop_active_badoption", "_memory:=" + memory, "_criterion:=loudest")
    assert r.returncode == 2
    assert "criterion" in r.stdout + r.stderr
