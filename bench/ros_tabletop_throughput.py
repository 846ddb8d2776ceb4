#!/usr/bin/python3
"""Throughput of mop_tabletop_node on the real mOSD clouds, next to `mop scene` in process.

Starts its own rosmaster on a free port and the node, then
  closed loop: publishes each cloud and waits for its markers (round trip per frame);
  sustained:   publishes the clouds at --rate Hz for --seconds and counts the frames the node
               finishes (it keeps the latest frame only, so this is its ceiling);
and reads the node's per-frame log (convert, scene, classify, publish [ms]). The reference is
the pipeline's time inside `mop scene --json` ("ms", a fresh process per cloud) and the same
pipeline in this process, warm (mop.scene.segment, second pass). Prints JSON.

  PYTHONPATH=build/python MOP_ROS_BIN=build/ros /usr/bin/python3 bench/ros_tabletop_throughput.py \\
      --mop build/apps/mop/mop --data ../shared/data --clouds 12
"""

import argparse
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "ros", "tests"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "ros", "scripts"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mop", default="build/apps/mop/mop")
    ap.add_argument("--bin", default=os.environ.get("MOP_ROS_BIN", "build/ros"))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "../../shared/data"))
    ap.add_argument("--clouds", type=int, default=12, help="mOSD learn clouds (every 45/N-th)")
    ap.add_argument("--rate", type=float, default=30.0)
    ap.add_argument("--seconds", type=float, default=20.0)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="mop_ros_bench_")
    os.environ["MOP_TEST_TMP"] = tmp
    import conftest
    from conftest import clean_env, free_port, wait_for

    ids = sorted({round(i * 44 / max(a.clouds - 1, 1)) for i in range(a.clouds)})
    paths = [os.path.join(a.data, "mosd", "learn", "learn%d.pcd" % i) for i in ids]
    ref_ms = []
    for p in paths:
        r = subprocess.run([a.mop, "-q", "scene", p, "--json"], check=True, capture_output=True,
                           text=True)
        ref_ms.append(json.loads(r.stdout)["ms"])

    # in process, warm: the same pipeline through the Python module (GIL released), 2nd pass
    import mop
    clouds = [mop.io.read_pcd(p) for p in paths]
    inproc_ms = []
    for rep in range(2):
        for c in clouds:
            t0 = time.perf_counter()
            mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"])
            if rep:
                inproc_ms.append(1000 * (time.perf_counter() - t0))

    port = free_port()
    os.makedirs(os.path.join(tmp, "ros_home", "log"), exist_ok=True)
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=clean_env(),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.environ.update(clean_env(port))
    import rosgraph
    import rospy
    from sensor_msgs.msg import PointCloud2
    from visualization_msgs.msg import MarkerArray

    def up():
        try:
            rosgraph.Master("/probe").getPid()
            return True
        except Exception:
            return False

    wait_for(up, 30, "rosmaster")
    rospy.init_node("mop_bench", anonymous=True, disable_signals=True)
    node = conftest.Node(port, ["points:=/bench/points"], "mop_bench_node")
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader(
        "pcd_to_bag", os.path.join(os.path.dirname(__file__), "..", "ros", "scripts", "mop_pcd_to_bag"))
    spec = importlib.util.spec_from_loader("pcd_to_bag", loader)
    pcd_to_bag = importlib.util.module_from_spec(spec)
    loader.exec_module(pcd_to_bag)
    msgs = [pcd_to_bag.cloud_message(mop.io.read_pcd(p), "camera", rospy.Time(0), i)
            for i, p in enumerate(paths)]
    got = {}
    sub = rospy.Subscriber("/mop_bench_node/markers", MarkerArray,
                           lambda m: got.setdefault(round(m.markers[0].header.stamp.to_sec(), 3),
                                                    time.perf_counter()), queue_size=100)
    pub = rospy.Publisher("/bench/points", PointCloud2, queue_size=2)
    wait_for(lambda: pub.get_num_connections() > 0 and sub.get_num_connections() > 0, 60,
             "the node")
    time.sleep(1.0)

    # closed loop, twice over the clouds (the first pass warms up)
    trips = []
    stamp = 1.0
    for rep in range(2):
        for m in msgs:
            m.header.stamp = rospy.Time.from_sec(stamp)
            t0 = time.perf_counter()
            pub.publish(m)
            wait_for(lambda: round(stamp, 3) in got, 60, "markers")
            if rep:
                trips.append(1000 * (got[round(stamp, 3)] - t0))
            stamp += 1
    # sustained
    first = stamp
    t0 = time.perf_counter()
    k = 0
    while time.perf_counter() - t0 < a.seconds:
        m = msgs[k % len(msgs)]
        m.header.stamp = rospy.Time.from_sec(stamp)
        pub.publish(m)
        stamp += 1
        k += 1
        time.sleep(max(0.0, t0 + k / a.rate - time.perf_counter()))
    time.sleep(2.0)
    done = [s for s in got if s >= first]
    span = (max(got[s] for s in done) - t0) if done else float("nan")
    node.stop()
    master.send_signal(signal.SIGINT)
    master.wait(15)
    frames = re.findall(r"in ([\d.]+) ms \(convert ([\d.]+), scene ([\d.]+), classify ([\d.]+), "
                        r"publish ([\d.]+)\)", node.output())
    frames = [[float(x) for x in f] for f in frames][len(msgs):len(msgs) * 2]  # the 2nd closed pass
    total, convert, scene, _, publish = zip(*frames)
    med = statistics.median
    print(json.dumps({
        "clouds": [os.path.basename(p) for p in paths],
        "mop_scene_cli_ms_median": med(ref_ms),
        "in_process_ms_median": med(inproc_ms),
        "closed_loop": {"round_trip_ms_median": med(trips), "fps": 1000 / med(trips),
                        "node_total_ms_median": med(total), "scene_ms_median": med(scene),
                        "convert_ms_median": med(convert), "publish_ms_median": med(publish),
                        "middleware_ms_median": med(t - s for t, s in zip(trips, scene))},
        "sustained": {"published": k, "rate_hz": a.rate, "processed": len(done),
                      "fps": len(done) / span if done else 0.0},
    }, indent=1))


if __name__ == "__main__":
    main()
