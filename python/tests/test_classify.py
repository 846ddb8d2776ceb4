"""mop.classify: a model trained through the Python module labels candidates as `mop scene
--model` does (the CLI reads the same model file through its own path)."""

import os

import numpy as np
import pytest

import mop
from conftest import DATA, TMP, data, mop_json
from mosd_model import train_mosd_model


@pytest.fixture(scope="module")
def model():
    data("mosd", "learn", "learn0.pcd")
    path, views = train_mosd_model(DATA, os.path.join(TMP, "py_classify"))
    assert views >= 12
    return path


def test_trained_model_has_the_classes_and_modes(model):
    clf = mop.classify.Classifier(model)
    assert clf.classes == ["box", "cylinder"]
    assert clf.mode == "2d+3d"
    info = mop_json("info", model)
    assert info["classes"] == ["box", "cylinder"]


def test_segment_with_model_matches_mop_scene_model(model):
    clf = mop.classify.Classifier(model)
    for name in ["learn10.pcd", "learn36.pcd"]:
        path = data("mosd", "learn", name)
        c = mop.io.read_pcd(path)
        got = mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"], model=clf)
        ref = mop_json("scene", path, "--model", model)["candidates"]
        assert len(got) == len(ref) > 0
        for k, (g, r) in enumerate(zip(got, ref)):
            assert g["label"] == r["label"], (name, k)
            assert g["confidence"] == pytest.approx(r["confidence"], abs=1e-5)
            assert set(g["scores"]) == {"box", "cylinder"}
            for cls, pr in r["probabilities"].items():
                assert g["probabilities"][cls] == pytest.approx(pr, abs=1e-5)
            assert sum(g["probabilities"].values()) == pytest.approx(1.0, abs=1e-5)
            # the same view classified by hand gives the same prediction
            v = mop.scene.candidate_view(c["xyz"], c["rgb"], c["width"], c["height"], g,
                                         seed=1 + k)
            p = clf.classify(v)
            assert p["label"] == g["label"]
            assert p["confidence"] == pytest.approx(g["confidence"], abs=1e-6)
    # a path works as model= too
    c = mop.io.read_pcd(data("mosd", "learn", "learn10.pcd"))
    by_path = mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"], model=model)
    assert [x["label"] for x in by_path] == [x["label"] for x in
                                              mop.scene.segment(c["xyz"], c["rgb"], 640, 480,
                                                                model=clf)]


def test_model_errors_name_the_file(tmp_path):
    with pytest.raises(mop.IoError, match="/nonexistent/m.mopmodel"):
        mop.classify.Classifier("/nonexistent/m.mopmodel")
    bad = tmp_path / "foreign.mopmodel"
    bad.write_text("not a model")
    with pytest.raises(mop.Error, match="foreign.mopmodel"):
        mop.classify.Classifier(str(bad))


def test_unknown_mode_is_invalid(model):
    with pytest.raises(mop.InvalidArgument, match="4d"):
        mop.classify.Classifier(model, mode="4d")
