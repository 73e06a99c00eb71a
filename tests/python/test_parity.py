# SPDX-License-Identifier: MIT
"""Python's parity with the C++ library: frames that know their names (Pose), the head's
chain (HeadGeometry, CamAxis, CamPos and its inverse), set_tool, centre_pixel, the image
Jacobian, Camera and HeadConfig; each against the C++ tests' known values and round trips."""
import numpy as np
import pytest

import headkit

RNG = np.random.default_rng(20261217)


def test_a_pose_knows_its_frames_and_refuses_to_compose_others():
    robot = headkit.RobotConfig()
    flange, cam = robot.flange_in_lab(), robot.head.cam_pos("left")
    assert (flange.to_frame, flange.from_frame) == ("LAB", "FLANGE")
    assert (cam.to_frame, cam.from_frame) == ("FLANGE", "CamPosL")
    composed = flange @ cam
    assert (composed.to_frame, composed.from_frame) == ("LAB", "CamPosL")
    assert composed.is_approx(robot.camera_in_lab("left"), 1e-12)
    with pytest.raises(headkit.InvalidArgument, match=r"Pose\(LAB <- FLANGE\) with Pose\(LAB <- CamPosL\)"):
        flange @ robot.camera_in_lab("left")
    with pytest.raises(headkit.InvalidArgument, match="FLANGE is not LAB"):
        flange @ flange
    inverse = flange.inverse()
    assert (inverse.to_frame, inverse.from_frame) == ("FLANGE", "LAB")
    assert np.allclose((flange @ inverse).matrix, np.eye(4), atol=1e-12)
    # Points: (3,) and (N, 3), of the source frame.
    points = RNG.uniform(-1000, 1000, (20, 3))
    mapped = flange @ points
    assert mapped.shape == (20, 3) and (flange @ points[3]).shape == (3,)
    assert np.allclose(inverse @ mapped, points, atol=1e-9)
    assert np.allclose(mapped, (flange.matrix @ np.c_[points, np.ones(20)].T).T[:, :3], atol=1e-9)


def test_a_pose_is_built_only_from_a_rigid_matrix_and_named_frames():
    assert headkit.Pose("OBJECT", "LAB", np.eye(4)).from_frame == "LAB"
    with pytest.raises(headkit.InvalidArgument, match="rigid|orthonormal"):
        headkit.Pose("A", "B", np.diag([2.0, 1, 1, 1]))
    with pytest.raises(headkit.InvalidArgument, match="source frame name"):
        headkit.Pose("A", "", np.eye(4))
    with pytest.raises(headkit.InvalidArgument, match="4 x 4"):
        headkit.Pose("A", "B", np.eye(3))


def test_functions_that_take_a_pose_refuse_the_wrong_frames_by_name():
    robot = headkit.RobotConfig()
    with pytest.raises(headkit.InvalidArgument, match=r"flange_in_lab must be a Pose\(LAB <- FLANGE\), not a "
                                                      r"Pose\(FLANGE <- LAB\)"):
        headkit.gaze_jacobian(robot.lab_in_flange(), [700.0, 1500.0, 900.0])
    with pytest.raises(headkit.InvalidArgument, match=r"Pose\(FLANGE <- CamPosR\), not a Pose\(FLANGE <- CamPosL\)"):
        headkit.cam_pos_angles("right", headkit.cam_pos("left", 0.1, 0.2))
    with pytest.raises(headkit.InvalidArgument, match=r"centre must be a Pose\(LAB <- FLANGE\) or a 4 x 4 matrix"):
        headkit.SwayMotion("flange", [1, 0, 0], 1.0, [0, 0, 1], 1.0)
    # A plain 4 x 4 array is taken as the caller says.
    assert headkit.gaze_jacobian(robot.flange_in_lab().matrix, [700.0, 1500.0, 900.0]).shape == (3, 6)


def test_the_head_geometry_is_the_reports_and_cam_axis_is_its_rigid_part():
    g = headkit.HeadGeometry()
    assert (g.neck_offset_mm, g.left_offset_mm, g.right_offset_mm, g.alt_offset_mm, g.az_offset_mm) == (
        -149.2, -12.7, 152.4, -65.1, 34.9)
    assert headkit.cam_axis("right").translation == pytest.approx([152.4, -149.2, 0], abs=1e-15)
    assert headkit.cam_axis("left").from_frame == "CamAxisL"
    g.neck_offset_mm = float("nan")
    with pytest.raises(headkit.InvalidArgument):
        g.validate()


def test_the_cameras_look_down_lab_y_at_the_zero_pose():
    robot = headkit.RobotConfig()  # INIT, head at 0
    left, right = robot.camera_in_lab("left").rotation, robot.camera_in_lab("right").rotation
    assert left[:, 2] == pytest.approx([0, 1, 0], abs=1e-15) and right[:, 2] == pytest.approx([0, 1, 0], abs=1e-15)
    assert left[:, 0] == pytest.approx([1, 0, 0], abs=1e-15) and left[:, 1] == pytest.approx([0, 0, -1], abs=1e-15)
    gap = robot.camera_in_lab("right").translation - robot.camera_in_lab("left").translation
    assert gap[0] == pytest.approx(165.1, abs=1e-9)


def test_cam_pos_and_its_inverse_round_trip():
    for _ in range(500):
        alt, az = RNG.uniform(-1.5, 1.5, 2)
        for eye in ("left", "right"):
            pose = headkit.cam_pos(eye, alt, az)
            assert headkit.cam_pos_angles(eye, pose) == pytest.approx((alt, az), abs=1e-9)
    head = headkit.HeadConfig()
    head.move(0.2, -0.3, 0.1)
    for eye in ("left", "right"):
        identity = head.cam_pos(eye) @ head.cam_pos_inverse(eye)
        assert (identity.to_frame, identity.from_frame) == ("FLANGE", "FLANGE")
        assert np.allclose(identity.matrix, np.eye(4), atol=1e-12)
    shifted = headkit.cam_pos("left", 0.1, 0.2).matrix
    shifted[0, 3] += 1.0  # no (alt, az) puts the lens there
    with pytest.raises(headkit.InvalidArgument):
        headkit.cam_pos_angles("left", shifted)


def test_set_tool_flange_and_a_remote_tool_point_keep_the_arm_where_it_is():
    robot = headkit.RobotConfig()
    robot.move_joints(np.radians([10, -20, 30, 5, -15, 40]))
    flange_before, t6_before = robot.flange_in_lab(), robot.t6_in_lab()
    # TOOL = FLANGE: A8 is the identity and TOOL coincides with FLANGE.
    robot.set_tool(headkit.ValLocation.flange_tool())
    assert np.allclose(robot.flange_in_tool().matrix, np.eye(4), atol=1e-12)
    assert robot.flange_in_lab().is_approx(flange_before, 1e-9) and robot.t6_in_lab().is_approx(t6_before, 1e-9)
    assert np.allclose(robot.tool_in_lab().matrix, flange_before.matrix, atol=1e-9)
    assert robot.tool_location.to_degrees() == pytest.approx([0, 0, 0, -180, 0, -90], abs=1e-9)
    # A remote tool point 500 mm out along T6's Z.
    robot.set_tool(headkit.ValLocation.from_degrees(0, 0, 500, 90, -90, 0))
    assert robot.flange_in_lab().is_approx(flange_before, 1e-9)
    assert np.linalg.norm(robot.tool_in_lab().translation - robot.t6_in_lab().translation) == pytest.approx(500)
    assert robot.location.to_list() == pytest.approx(headkit.ValLocation.of_matrix(robot.tool_in_lab()).to_list())
    # NULLTOOL again: A8 is Rx(-90).
    robot.set_tool(headkit.ValLocation.null_tool())
    assert robot.flange_in_tool().rotation == pytest.approx(np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]]), abs=1e-12)


def test_centre_pixel_brings_a_seen_point_to_the_centre_at_its_depth():
    camera = headkit.Intrinsics()
    for _ in range(200):
        eye = ("left", "right")[RNG.integers(2)]
        current = tuple(RNG.uniform(-0.5, 0.5, 2))
        pixel = RNG.uniform(20, 490, 2)
        depth = RNG.uniform(400, 5000)
        ray = [(pixel[0] - camera.centre_x_px) / camera.focal_px,
               (pixel[1] - camera.centre_y_px) / (camera.focal_px * camera.aspect), 1.0]
        point = headkit.cam_pos(eye, *current) @ (depth * np.array(ray))  # FLANGE
        assert headkit.project(eye, *current, point)[0] == pytest.approx(pixel, abs=1e-6)
        after = headkit.centre_pixel(eye, current, pixel, depth)
        assert headkit.project(eye, *after, point)[0] == pytest.approx([255, 255], abs=1e-6)
    with pytest.raises(headkit.InvalidArgument, match="two values"):
        headkit.centre_pixel("left", (0.0, 0.0), [1.0, 2.0, 3.0])


def test_the_image_jacobian_predicts_a_points_pixel_velocity():
    robot = headkit.RobotConfig()
    target = np.array([700.0, 1500.0, 900.0])
    angles = (0.05, -0.1)
    twist_j, eye_j = headkit.image_jacobian("right", angles, robot.flange_in_lab(), target)
    assert twist_j.shape == (2, 6) and eye_j.shape == (2, 2)
    flange = robot.flange_in_lab().matrix
    dt = 1e-6
    for k in range(6):
        twist = np.zeros(6)
        twist[k] = 100.0 if k < 3 else 0.5
        v, w = twist[:3], twist[3:]
        kx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) * dt
        moved = flange.copy()
        moved[:3, :3] = (np.eye(3) + kx + kx @ kx / 2) @ flange[:3, :3]
        moved[:3, 3] += v * dt

        def pixel(m):
            return headkit.project("right", *angles, (np.linalg.inv(m) @ np.append(target, 1))[:3])[0]

        assert (pixel(moved) - pixel(flange)) / dt == pytest.approx(twist_j @ twist, rel=1e-3, abs=1e-3)


def test_camera_and_head_config_carry_intrinsics_and_geometry_into_the_robot():
    geometry = headkit.HeadGeometry()
    geometry.neck_offset_mm = -100.0
    left = headkit.Camera()
    left.intrinsics.focal_px = 500.0
    head = headkit.HeadConfig(geometry, left)
    assert head.geometry.neck_offset_mm == -100.0
    assert head.cam_axis("left").translation[1] == pytest.approx(-100.0)
    assert head.camera("left").intrinsics.focal_px == 500.0 and head.camera("right").intrinsics.focal_px == 980.5
    assert head.camera("left").lens().shape == (4, 4)
    assert tuple(head.camera("left").phys_to_pixel()) == (255.0, 255.0)
    robot = headkit.RobotConfig(head)
    # What the robot hands out is a copy: changing it cannot leave the cached frames stale.
    robot.location.x_mm = 0.0
    robot.head.geometry.neck_offset_mm = 0.0
    assert robot.location.x_mm == 650.0 and robot.head.geometry.neck_offset_mm == -100.0
    target = np.array([700.0, 1500.0, 900.0])
    robot.fixate_lab(target)
    off = np.array([[750.0, 1500.0, 900.0]])
    near_left = robot.project("left", off)[0] - 255
    near_right = robot.project("right", off)[0] - 255
    # Each eye's own focal length: the same 50 mm is about half as many pixels on the left.
    assert near_left[0] / near_right[0] == pytest.approx(500.0 / 980.5, rel=0.05)
    robot.head.camera("right").intrinsics.focal_px = 500.0  # changes stay in the robot
    assert robot.project("right", off)[0][0] - 255 == pytest.approx(near_right[0] * 500.0 / 980.5, rel=1e-9)
    rig = robot.head.stereo_rig()
    assert np.abs(rig.triangulate(robot.project("left", target), robot.project("right", target))[0] -
                  robot.lab_in_flange() @ target).max() < 1e-6
