"""Fixtures of the ROS node tests: a real rosmaster on a free port of this machine, a bag made
from the real clouds in ../shared/data, and the node under test started without rosrun."""

import os
import shutil
import signal
import socket
import subprocess
import time

import pytest

BIN = os.environ.get("MOP_ROS_BIN", "")
MOP = os.environ.get("MOP_CLI", "mop")
SHARED = os.environ.get("MOP_SHARED_DIR", os.path.join(os.path.dirname(__file__), "../../../shared"))
TMP = os.environ.get("MOP_TEST_TMP", "/tmp")

# Real Kinect clouds: boxes, stacked boxes, occluded objects, cylinders (mOSD learn).
CLOUDS = ["mosd/learn/learn3.pcd", "mosd/learn/learn20.pcd", "mosd/learn/learn28.pcd",
          "mosd/learn/learn40.pcd"]


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def clean_env(port=None):
    """The environment of child processes: Debian's ROS, logs under the test folder, and the
    master only when `port` is given (the node gets it from __master:=)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env["ROS_HOME"] = os.path.join(TMP, "ros_home")
    env["ROS_LOG_DIR"] = os.path.join(TMP, "ros_home", "log")
    env["ROS_IP"] = "127.0.0.1"
    env["ROSCONSOLE_STDOUT_LINE_BUFFERED"] = "1"  # the node's log lines reach its log file at once
    if port is not None:
        env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    return env


def wait_for(predicate, timeout, what):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


@pytest.fixture(scope="session")
def shared_clouds():
    paths = [os.path.join(SHARED, "data", c) for c in CLOUDS]
    missing = [p for p in paths if not os.path.exists(p)]
    if missing:
        pytest.skip("real clouds not found (%s): ../shared/data is absent" % missing[0])
    return paths


@pytest.fixture(scope="session")
def master():
    """A real rosmaster (not roscore's launch machinery) on a free port, for the whole session."""
    port = free_port()
    os.makedirs(os.path.join(TMP, "ros_home", "log"), exist_ok=True)
    log = open(os.path.join(TMP, "rosmaster_%d.log" % port), "w")
    proc = subprocess.Popen(["rosmaster", "--core", "-p", str(port), "-w", "2"],
                            env=clean_env(), stdout=log, stderr=subprocess.STDOUT)
    uri = "http://127.0.0.1:%d" % port
    os.environ.update(clean_env(port))
    import rosgraph

    def up():
        try:
            rosgraph.Master("/probe", master_uri=uri).getPid()
            return True
        except Exception:
            return False

    wait_for(up, 30, "rosmaster on port %d" % port)
    import rospy
    rospy.init_node("mop_test", anonymous=True, disable_signals=True)
    yield port
    rospy.signal_shutdown("tests done")
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(15)
    except subprocess.TimeoutExpired:
        proc.kill()
    log.close()


class Node:
    """A mop node (mop_tabletop_node, mop_active_node) started as a user would: by path, with
    __master:= and remappings."""

    def __init__(self, port, args, name, exe="mop_tabletop_node"):
        self.log_path = os.path.join(TMP, "%s_%d.log" % (name, port))
        self.log = open(self.log_path, "w")
        exe = os.path.join(BIN, exe)
        self.proc = subprocess.Popen([exe, "__master:=http://127.0.0.1:%d" % port,
                                      "__name:=" + name] + args,
                                     env=clean_env(), stdout=self.log, stderr=subprocess.STDOUT)
        self.name = "/" + name

    def output(self):
        with open(self.log_path) as f:
            return f.read()

    def stop(self):
        """SIGINT, as Ctrl-C: returns the exit status (None when it had to be killed)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
                self.log.close()
                return None
        self.log.close()
        return self.proc.returncode


@pytest.fixture
def start_node(master):
    nodes = []

    def start(args=(), name="mop_tabletop_node", exe="mop_tabletop_node"):
        n = Node(master, list(args), name, exe)
        nodes.append(n)
        return n

    yield start
    for n in nodes:
        n.stop()


@pytest.fixture(scope="session")
def bag(shared_clouds):
    """The real clouds as a bag on /camera/depth_registered/points, 4 s apart."""
    path = os.path.join(TMP, "mop_real_clouds.bag")
    subprocess.run([os.path.join(BIN, "mop_pcd_to_bag"), path] + shared_clouds +
                   ["--period", "4"], check=True, env=clean_env())
    return path


@pytest.fixture(scope="session")
def mop_scene(shared_clouds):
    """`mop scene --json` of every cloud (the reference the node is checked against)."""
    import json
    out = {}
    for p in shared_clouds:
        r = subprocess.run([MOP, "-q", "scene", p, "--json"], check=True, capture_output=True,
                           text=True)
        out[p] = json.loads(r.stdout)
    return out
