"""mop.features.fuse against the pinhole model computed with numpy (Eq. 1-2): a ToF camera
shifted 5 cm along x from the colour camera sees a wall at 1 m."""

import json

import numpy as np
import pytest

import mop


def test_fuse_projects_tof_points_into_the_colour_image(tmp_path):
    eye = np.eye(4).tolist()
    T = np.eye(4)
    T[0, 3] = 0.05  # ToF origin 5 cm right of the colour camera
    cal = {"format": "mop-tof-color-calibration", "version": 1,
           "color": {"intrinsics": dict(fx=300.0, fy=300.0, cx=159.5, cy=119.5, width=320,
                                        height=240), "T_camera_in_world": eye},
           "tof": {"intrinsics": dict(fx=100.0, fy=100.0, cx=39.5, cy=29.5, width=80,
                                      height=60), "T_camera_in_world": eye},
           "T_tof_in_color": T.tolist()}
    path = tmp_path / "cal.json"
    path.write_text(json.dumps(cal))
    u = np.arange(320, dtype=np.uint16)[None, :].repeat(240, 0)
    v = np.arange(240, dtype=np.uint16)[:, None].repeat(320, 1)
    color = np.stack([(u % 256).astype(np.uint8), (v % 256).astype(np.uint8),
                      np.full((240, 320), 7, np.uint8)], axis=-1)
    depth = np.ones((60, 80), np.float32)
    f = mop.features.fuse(str(path), color, depth, upsample_factor=1)
    pts, valid = f["points"], f["valid"] > 0
    assert pts.shape == (60, 80, 3) and valid.sum() > 0.9 * valid.size
    # colour-frame points: the ToF's z = 1 m points moved by the ToF's offset
    np.testing.assert_allclose(pts[valid][:, 2], 1.0, atol=1e-5)
    ut = np.arange(80)[None, :].repeat(60, 0)
    np.testing.assert_allclose(pts[..., 0][valid], ((ut - 39.5) / 100.0 + 0.05)[valid], atol=1e-5)
    # their colour is the colour image's pixel they project to (x = fx X / Z + cx)
    uc = np.rint(300.0 * pts[..., 0] / pts[..., 2] + 159.5)[valid].astype(int)
    assert np.abs(f["color"][..., 0][valid].astype(int) - uc % 256).max() <= 1
    assert (f["color"][..., 2][valid] == 7).all()


def test_fuse_errors():
    with pytest.raises(mop.IoError, match="/nonexistent/cal.json"):
        mop.features.fuse("/nonexistent/cal.json", np.zeros((4, 4, 3), np.uint8),
                          np.ones((4, 4), np.float32))
