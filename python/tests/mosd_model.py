"""A small composite classifier trained through the Python module on real mOSD candidates
(class "box": learn 0-16, class "cylinder": learn 33-44) with two quick global descriptors,
for the tests of the Python module and of the ROS node."""

import os

import mop

TRAIN = {"box": [0, 1, 2, 3, 5, 6], "cylinder": [33, 34, 35, 39, 40, 43]}
DESCRIPTORS = ["color", "d2"]


def train_mosd_model(data_dir, out_dir):
    """Returns (model path, number of training views)."""
    views = []
    for cls, ids in TRAIN.items():
        for n in ids:
            c = mop.io.read_pcd(os.path.join(data_dir, "mosd", "learn", "learn%d.pcd" % n))
            for k, cand in enumerate(mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"])):
                v = mop.scene.candidate_view(c["xyz"], c["rgb"], c["width"], c["height"], cand,
                                             seed=1 + k)
                v["category"] = cls
                v["instance"] = "learn%d-%d" % (n, k)  # every candidate its own object
                views.append(v)
    os.makedirs(out_dir, exist_ok=True)
    feat = os.path.join(out_dir, "mosd.mopfeat")
    mop.features.extract(views, feat, names=DESCRIPTORS)
    model = os.path.join(out_dir, "mosd.mopmodel")
    mop.classify.train(feat, model, quick=True, words=8)
    return model, len(views)
