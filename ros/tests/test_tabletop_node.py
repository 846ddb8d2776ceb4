"""mop_tabletop_node against `mop scene` on the real clouds, played from a bag to a real master."""

import os
import subprocess
import threading
import time

import numpy as np
import pytest

from conftest import clean_env, wait_for

TOPIC = "/camera/depth_registered/points"


class Collector:
    """Markers and candidate clouds of a node, by header stamp."""

    def __init__(self, node_name):
        import rospy
        from sensor_msgs.msg import PointCloud2
        from visualization_msgs.msg import MarkerArray
        self.lock = threading.Lock()
        self.markers, self.clouds = {}, {}
        self.subs = [
            rospy.Subscriber(node_name + "/markers", MarkerArray, self._on_markers, queue_size=50),
            rospy.Subscriber(node_name + "/candidates", PointCloud2, self._on_cloud, queue_size=50),
        ]

    def _on_markers(self, msg):
        with self.lock:
            stamp = [m.header.stamp.to_sec() for m in msg.markers][0]
            self.markers[round(stamp, 3)] = msg

    def _on_cloud(self, msg):
        with self.lock:
            self.clouds[round(msg.header.stamp.to_sec(), 3)] = msg

    def close(self):
        for s in self.subs:
            s.unregister()


def subscribed(node_name, topic):
    import rosgraph
    master = rosgraph.Master("/mop_test_probe")
    _, subs, _ = master.getSystemState()
    return any(t == topic and node_name in nodes for t, nodes in subs)


def connected(node_name):
    """True when the node publishes its topics (its advertise calls reached the master)."""
    import rosgraph
    pubs, _, _ = rosgraph.Master("/mop_test_probe").getSystemState()
    topics = {t for t, nodes in pubs if node_name in nodes}
    return {node_name + "/markers", node_name + "/candidates"} <= topics


def labels_of(cloud_msg):
    from sensor_msgs import point_cloud2
    return np.array([p[0] for p in point_cloud2.read_points(cloud_msg, field_names=("label",))],
                    dtype=np.int64)


def test_node_markers_match_mop_scene(start_node, bag, mop_scene, shared_clouds):
    node = start_node(["points:=" + TOPIC])
    wait_for(lambda: subscribed(node.name, TOPIC) and connected(node.name), 60, "the node")
    col = Collector(node.name)
    time.sleep(1.0)  # subscriber connections
    subprocess.run(["rosbag", "play", "-q", "-d", "3", bag], check=True, env=clean_env(
        int(os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1])), timeout=300)
    stamps = [round(1.0 + 4.0 * i, 3) for i in range(len(shared_clouds))]
    wait_for(lambda: all(s in col.markers and s in col.clouds for s in stamps), 120,
             "markers of every frame (node log:\n%s)" % node.output())
    col.close()
    for stamp, path in zip(stamps, shared_clouds):
        ref = mop_scene[path]["candidates"]
        markers = col.markers[stamp].markers
        texts = [m for m in markers if m.ns == "labels"]
        boxes = [m for m in markers if m.ns == "boxes"]
        # one text label and one box per candidate of `mop scene`
        assert len(texts) == len(ref), path
        assert len(boxes) == len(ref), path
        assert len(ref) > 0, path
        for k, c in enumerate(ref):
            box = next(m for m in boxes if m.id == k)
            centre = np.mean(np.array(c["box_corners"]), axis=0)
            got = np.array([box.pose.position.x, box.pose.position.y, box.pose.position.z])
            assert np.allclose(got, centre, atol=1e-4), (path, k, got, centre)
            text = next(m for m in texts if m.id == k)
            assert text.text == "#%d %d points" % (k, c["points"]), (path, text.text)
            assert box.header.frame_id == "camera_rgb_optical_frame"
        # the candidate cloud: label k + 1 on exactly the points of candidate k
        labels = labels_of(col.clouds[stamp])
        counts = np.bincount(labels, minlength=len(ref) + 1)
        assert counts[0] == 0
        assert list(counts[1:]) == [c["points"] for c in ref], path
    assert node.stop() == 0, "the node did not exit cleanly on SIGINT:\n" + node.output()
    log = node.output()
    assert log.count("candidates in") == len(stamps)  # per-frame time logged
    assert "ms (convert" in log


def test_node_parameters_are_mop_scene_options(start_node, bag, shared_clouds):
    """~plain and ~bandwidth act as `mop scene --plain --bandwidth`."""
    import json
    import rosbag
    import rospy
    from sensor_msgs.msg import PointCloud2
    path = shared_clouds[1]
    ref = json.loads(subprocess.run([os.environ.get("MOP_CLI", "mop"), "-q", "scene", path,
                                     "--plain", "--bandwidth", "0.07", "--json"], check=True,
                                    capture_output=True, text=True).stdout)["candidates"]
    node = start_node(["points:=/mop_test/points", "_plain:=true", "_bandwidth:=0.07"],
                      name="mop_plain")
    wait_for(lambda: subscribed(node.name, "/mop_test/points") and connected(node.name), 60,
             "the node")
    col = Collector(node.name)
    pub = rospy.Publisher("/mop_test/points", PointCloud2, queue_size=1, latch=True)
    with rosbag.Bag(bag) as b:
        msg = [m for _, m, _ in b.read_messages(topics=[TOPIC])][1]
    wait_for(lambda: pub.get_num_connections() > 0, 30, "the node's subscription")
    pub.publish(msg)
    stamp = round(msg.header.stamp.to_sec(), 3)
    wait_for(lambda: stamp in col.markers, 120, "markers (node log:\n%s)" % node.output())
    col.close()
    texts = [m for m in col.markers[stamp].markers if m.ns == "labels"]
    assert [t.text for t in texts] == ["#%d %d points" % (k, c["points"]) for k, c in enumerate(ref)]
    assert node.stop() == 0
    assert '"bandwidth":0.07' in node.output()


def test_node_drops_stale_frames(start_node, bag):
    """A burst of frames: the node processes the newest, not every one."""
    import rosbag
    import rospy
    from sensor_msgs.msg import PointCloud2
    node = start_node(["points:=/mop_test/burst"], name="mop_burst")
    wait_for(lambda: subscribed(node.name, "/mop_test/burst") and connected(node.name), 60,
             "the node")
    col = Collector(node.name)
    pub = rospy.Publisher("/mop_test/burst", PointCloud2, queue_size=20)
    with rosbag.Bag(bag) as b:
        msg = [m for _, m, _ in b.read_messages(topics=[TOPIC])][0]
    wait_for(lambda: pub.get_num_connections() > 0, 30, "the node's subscription")
    time.sleep(0.5)
    n = 8
    for i in range(n):
        msg.header.stamp = rospy.Time(100 + i)
        pub.publish(msg)
    last = 100.0 + n - 1
    wait_for(lambda: last in col.markers, 120, "the last frame (node log:\n%s)" % node.output())
    time.sleep(2.0)
    col.close()
    processed = sorted(col.markers)
    assert processed[-1] == last
    assert len(processed) < n, "every frame of the burst was processed: %s" % processed
    assert node.stop() == 0


def test_node_rejects_a_bad_parameter(master):
    from conftest import BIN
    r = subprocess.run([os.path.join(BIN, "mop_tabletop_node"),
                        "__master:=http://127.0.0.1:%d" % master, "__name:=mop_bad",
                        "_bandwidth:=-1"], env=clean_env(), capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2
    assert "bandwidth" in r.stdout + r.stderr


def test_node_rejects_a_missing_model(master):
    from conftest import BIN
    r = subprocess.run([os.path.join(BIN, "mop_tabletop_node"),
                        "__master:=http://127.0.0.1:%d" % master, "__name:=mop_nomodel",
                        "_model:=/nonexistent/model.mopmodel"], env=clean_env(),
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert "/nonexistent/model.mopmodel" in r.stdout + r.stderr


def test_node_labels_candidates_with_a_model(start_node, bag, shared_clouds):
    """~model: the text markers are `mop scene --model`'s "label (probability)"."""
    import json
    import sys
    import rosbag
    import rospy
    from sensor_msgs.msg import PointCloud2
    from conftest import MOP, SHARED, TMP
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python", "tests"))
    from mosd_model import train_mosd_model
    model, _ = train_mosd_model(os.path.join(SHARED, "data"), os.path.join(TMP, "ros_model"))
    node = start_node(["points:=/mop_test/model_points", "_model:=" + model], name="mop_model")
    wait_for(lambda: subscribed(node.name, "/mop_test/model_points") and connected(node.name),
             60, "the node")
    col = Collector(node.name)
    pub = rospy.Publisher("/mop_test/model_points", PointCloud2, queue_size=5)
    with rosbag.Bag(bag) as b:
        msgs = [m for _, m, _ in b.read_messages(topics=[TOPIC])]
    wait_for(lambda: pub.get_num_connections() > 0, 30, "the node's subscription")
    time.sleep(0.5)
    for i in [0, 3]:  # boxes, cylinders
        pub.publish(msgs[i])
        stamp = round(msgs[i].header.stamp.to_sec(), 3)
        wait_for(lambda: stamp in col.markers, 120, "markers (node log:\n%s)" % node.output())
        ref = json.loads(subprocess.run([MOP, "-q", "scene", shared_clouds[i], "--model", model,
                                         "--json"], check=True, capture_output=True,
                                        text=True).stdout)["candidates"]
        texts = sorted((m for m in col.markers[stamp].markers if m.ns == "labels"),
                       key=lambda m: m.id)
        assert [t.text for t in texts] == ["%s (%.2f)" % (c["label"], c["probabilities"][c["label"]])
                                           for c in ref]
    col.close()
    assert node.stop() == 0
    assert "mode 2d+3d" in node.output()
