"""Arm files from Python (docs/arm_file.md): every kind and the prototype saved and loaded give the same
poses and dynamics to the last bit; a mistake in a file is an ArmFileError naming the file, line and
field; dicts, numpy values and paths are taken as a user would pass them."""

import contextlib
import json

import numpy as np
import pytest

import modalkin as mk


def rz(angle, z=0.0):
    T = np.eye(4)
    c, s = np.cos(angle), np.sin(angle)
    T[:2, :2] = [[c, -s], [s, c]]
    T[2, 3] = z
    return T


def tilted(rng):
    """A rigid transform with every entry in play (not exactly representable in a short decimal)."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    angle = rng.uniform(0.1, 1.0)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    T[:3, 3] = rng.normal(scale=0.01, size=3)
    return T


SECTIONS = {
    "extensors": [mk.SectionParameters(0.15, 0.0125, -0.01, 0.06), mk.SectionParameters(0.13, 0.011, 0.0, 0.05)],
    "extensible_bending": [mk.ExtensibleBendingParameters(max_bend=2.1, min_length=0.1, max_length=0.17)] * 2,
    "inextensible_bending": [mk.InextensibleBendingParameters(length=0.14, max_bend=2.5),
                             mk.InextensibleBendingParameters(length=0.1, max_bend=1.9)],
    "tendon_pairs": [mk.TendonPairsParameters(length=0.12, radius=0.008, max_pull=0.012)] * 2,
    "segmented_extensors": [mk.SegmentedSectionParameters(0.15, 0.0125, 0.0, 0.06, 5)] * 2,
}


def arms(rng):
    for kind, sections in SECTIONS.items():
        yield mk.Arm(sections, np.stack([tilted(rng) for _ in sections]), tilted(rng), model="exact")
    yield mk.Arm(SECTIONS["tendon_pairs"], np.stack([rz(0.4), rz(1.1, 0.003)]), tilted(rng), model="exact",
                 routed=True)


def random_joints(arm, rng, rows=50):
    lower, upper = arm.lower_limits, arm.upper_limits
    return arm.project_to_limits(lower + rng.uniform(size=(rows, arm.num_joints)) * (upper - lower))


def test_every_kind_comes_back_to_the_last_bit(tmp_path):
    rng = np.random.default_rng(25)
    for arm in arms(rng):
        path = tmp_path / f"{arm.kind}.json"
        arm.save(path)
        again = mk.Arm.load(path)
        assert (again.kind, again.model, again.routed) == (arm.kind, arm.model, arm.routed)
        Q = random_joints(arm, rng)
        for xi in (arm.num_sections, 0.7, 1.5):
            assert np.array_equal(again.pose(Q, xi=xi), arm.pose(Q, xi=xi)), (arm.kind, xi)
        assert np.array_equal(again.joint_offsets, arm.joint_offsets) and np.array_equal(again.base, arm.base)
        assert again.to_dict() == arm.to_dict() == json.loads(path.read_text())
        assert np.array_equal(mk.Arm.from_dict(arm.to_dict()).pose(Q), arm.pose(Q))


def test_dynamics_come_back_to_the_last_bit(tmp_path):
    rng = np.random.default_rng(3)
    for arm in arms(rng):
        physics = [mk.SectionPhysics(0.05 + 0.01 * k, disc_radius=0.01, bending_stiffness=0.004,
                                     axial_stiffness=30.0 * k, joint_stiffness=rng.uniform(100, 700, arm.dof),
                                     joint_damping=5.0, limit_stiffness=1e4) for k in range(arm.num_sections)]
        tips = [mk.TipBody(), mk.TipBody(0.03, [0.001, 0.0, 0.01], np.diag([1e-6, 2e-6, 3e-6]))]
        dyn = mk.Dynamics(arm, physics, tips, gravity=[0.5, -1.0, -9.7])
        path = tmp_path / f"{arm.kind}_dynamics.json"
        dyn.save(path)
        again = mk.Dynamics.load(path)
        assert np.array_equal(again.gravity, dyn.gravity) and again.num_nodes == dyn.num_nodes
        for q in random_joints(arm, rng, rows=5):
            q = np.asarray(q)
            v = rng.normal(size=q.size) * 0.1
            assert np.array_equal(again.mass_matrix(q), dyn.mass_matrix(q)), arm.kind
            assert np.array_equal(again.bias_forces(q, v), dyn.bias_forces(q, v)), arm.kind
        # The geometry alone reads too; Dynamics needs the physics.
        assert np.array_equal(mk.Arm.load(path).joint_offsets, arm.joint_offsets)
        arm.save(path)
        with pytest.raises(mk.ArmFileError, match="no physics"):
            mk.Dynamics.load(path)


def test_the_prototype_file_is_the_papers_arm():
    assert mk.PAPER_PROTOTYPE_FILE.is_file()
    arm, paper = mk.Arm.load(mk.PAPER_PROTOTYPE_FILE), mk.prototype_arm()
    Q = random_joints(paper, np.random.default_rng(2015))
    assert np.array_equal(arm.pose(Q), paper.pose(Q))
    dyn, paper_dyn = mk.Dynamics.load(str(mk.PAPER_PROTOTYPE_FILE)), mk.prototype_dynamics(paper)
    q = Q[0]
    assert np.array_equal(dyn.mass_matrix(q), paper_dyn.mass_matrix(q))
    assert np.array_equal(dyn.bias_forces(q, q), paper_dyn.bias_forces(q, q))


def write(tmp_path, text, name="my_arm.json"):
    path = tmp_path / name
    path.write_text(text)
    return path


SECTION = '{"length": 0.12, "radius": 0.008, "max_pull": 0.012}'
HEAD = '{\n"modalkin_arm": 1,\n"kind": "tendon_pairs",\n'  # lines 1-3


@pytest.mark.parametrize("text, field, line, says", [
    ('{\n"modalkin_arm": 2\n}', "/modalkin_arm", 2, "schema version 2"),
    ('{"kind": "tendon_pairs"}', "/", 1, "missing field 'modalkin_arm'"),
    (HEAD + '"sections": [\n' + SECTION + ',\n{"length": 0.12,\n"max_pull": 0.012}]}', "/sections/1/radius", 6,
     "missing field 'radius'"),
    (HEAD + '"units": {"length": "m",\n"angle": "degrees"},\n"sections": [' + SECTION + "]}", "/units/angle", 5,
     "unknown unit 'degrees'"),
    (HEAD + '"sections": [\n{"length": 0.12, "radius": 0.008,\n"max_pull": "12 mm"}]}', "/sections/0/max_pull", 6,
     "expected a number (length), got a string"),
    ('{\n"modalkin_arm": 1,\n"kind": "tendon_pair",\n"sections": []}', "/kind", 3, "unknown kind 'tendon_pair'"),
    (HEAD + '"sections": [' + SECTION + '],\n"modle": "exact"}', "/modle", 5, "unknown field 'modle'"),
    (HEAD + '"sections": [' + SECTION + ',\n]}', "", 5, "not valid JSON"),
])
def test_a_mistake_names_the_file_line_and_field(tmp_path, text, field, line, says):
    path = write(tmp_path, text)
    with pytest.raises(mk.ArmFileError) as raised:
        mk.Arm.load(path)
    e = raised.value
    assert isinstance(e, ValueError)
    assert (e.source, e.line, e.field) == (str(path), line, field), str(e)
    assert str(e).startswith(f"{path}:{line}: ") and says in str(e), str(e)


def test_dicts_take_numpy_values_and_report_fields_without_lines():
    d = mk.prototype_arm().to_dict()
    d["sections"][0]["radius"] = np.float64(0.012)
    d["base"] = {"translation": np.array([0.0, 0.0, 0.1])}
    arm = mk.Arm.from_dict(d)
    assert arm.sections[0].radius == 0.012 and arm.base[2, 3] == 0.1
    d["sections"][2]["l_max"] = "0.06"
    with pytest.raises(mk.ArmFileError) as raised:
        mk.Arm.from_dict(d)
    assert (raised.value.source, raised.value.line, raised.value.field) == ("<dict>", 0, "/sections/2/l_max")
    with pytest.raises(TypeError):
        mk.Arm.from_dict([1, 2])
    with pytest.raises(TypeError):
        mk.Arm.from_dict({"modalkin_arm": 1, "kind": object()})


def test_units_and_a_hand_written_file(tmp_path):
    """A file as a person writes it: millimetres and degrees, an axis-angle offset, defaults left out."""
    path = write(tmp_path, """{
      "modalkin_arm": 1,
      "name": "a two-section tendon arm hanging from the ceiling",
      "units": {"length": "mm", "angle": "deg"},
      "kind": "tendon_pairs",
      "routed": true,
      "base": {"translation": [0, 0, 600], "rotation": {"axis": [1, 0, 0], "angle": 180}},
      "sections": [
        {"length": 180, "radius": 8, "max_pull": 12, "joint_offset": {"rotation": {"axis": [0, 0, 1], "angle": 45}}},
        {"length": 150, "radius": 6, "max_pull": 10}
      ]
    }""")
    arm = mk.Arm.load(path)
    assert arm.routed and arm.model == "exact" and arm.sections[0].length == 0.18 and arm.sections[1].radius == 0.006
    np.testing.assert_allclose(arm.base, [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0.6], [0, 0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(arm.joint_offsets[0][:3, :3] @ [1, 0, 0], [0.5**0.5, 0.5**0.5, 0], atol=1e-15)
    np.testing.assert_allclose(arm.tip_pose(arm.zero_joints())[:3, 3], [0, 0, 0.6 - 0.33], atol=1e-15)


def test_rotation_matrices_are_read_by_rows_and_every_physical_field_counts(tmp_path):
    """Rotations given as matrices by rows, as docs/arm_file.md says, not symmetric (a matrix read by
    columns shows), a tip body and every physical field: the same arm and dynamics as built here from
    the numbers the file means, Rz(30 deg) Rx(20 deg) and Ry(25 deg) Rz(-40 deg) by numpy."""
    c, s = np.cos, np.sin
    a, b = np.radians(30), np.radians(20)
    base = np.eye(4)
    base[:3, :3] = np.array([[c(a), -s(a), 0], [s(a), c(a), 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, c(b), -s(b)], [0, s(b), c(b)]])
    base[:3, 3] = [0.1, -0.05, 0.6]
    a, b = np.radians(25), np.radians(-40)
    offset = np.eye(4)
    offset[:3, :3] = np.array([[c(a), 0, s(a)], [0, 1, 0], [-s(a), 0, c(a)]]) @ np.array([[c(b), -s(b), 0], [s(b), c(b), 0], [0, 0, 1]])
    offset[:3, 3] = [0.002, -0.003, 0.012]
    rows = lambda R: [[repr(float(x)) for x in row] for row in R[:3, :3]]  # noqa: E731
    matrix = lambda R: "[" + ", ".join("[" + ", ".join(r) + "]" for r in rows(R)) + "]"  # noqa: E731
    path = write(tmp_path, """{
      "modalkin_arm": 1, "kind": "extensors",
      "base": {"translation": [0.1, -0.05, 0.6], "rotation": BASE},
      "sections": [
        {"rest_length": 0.2, "radius": 0.015, "l_min": -0.01, "l_max": 0.05,
         "joint_offset": {"translation": [0.002, -0.003, 0.012], "rotation": OFFSET},
         "physics": {"mass": 0.12, "slice_inertia": [2e-4, 2.5e-4, 3e-4], "bending_stiffness": 0.03,
                     "axial_stiffness": 900, "rest_arc_length": 0.205, "joint_stiffness": [10, 20, 30],
                     "joint_damping": 4, "limit_stiffness": 5000, "limit_tolerance": 0.1}},
        {"rest_length": 0.15, "radius": 0.012, "l_min": 0.0, "l_max": 0.04,
         "physics": {"mass": 0.08, "disc_radius": 0.012, "bending_stiffness": 0.02, "joint_damping": [1, 2, 3],
                     "limit_restitution": 0.75},
         "tip_body": {"mass": 0.03, "center": [0.004, -0.002, 0.015],
                      "inertia": [2e-5, 3e-7, -4e-7, 3e-7, 2.2e-5, 5e-7, -4e-7, 5e-7, 1.5e-5]}}
      ],
      "dynamics": {"gravity": [0.5, -0.2, -9.7], "quadrature_nodes": 7}
    }""".replace("BASE", matrix(base)).replace("OFFSET", matrix(offset)))
    from_file = mk.Dynamics.load(path)
    np.testing.assert_allclose(from_file.arm.base, base, rtol=0, atol=1e-15)
    np.testing.assert_allclose(from_file.arm.joint_offsets[0], offset, rtol=0, atol=1e-15)
    arm = mk.Arm([mk.SectionParameters(0.2, 0.015, -0.01, 0.05), mk.SectionParameters(0.15, 0.012, 0.0, 0.04)],
                 [offset, np.eye(4)], base, model="exact")
    physics = [mk.SectionPhysics(0.12, [2e-4, 2.5e-4, 3e-4], bending_stiffness=0.03, axial_stiffness=900,
                                 rest_arc_length=0.205, joint_stiffness=[10, 20, 30], joint_damping=4,
                                 limit_stiffness=5000, limit_tolerance=0.1),
               mk.SectionPhysics(0.08, bending_stiffness=0.02, joint_damping=[1, 2, 3], disc_radius=0.012,
                                 limit_restitution=0.75)]
    assert [p.limit_restitution for p in from_file.physics] == [None, 0.75]
    inertia = np.array([[2e-5, 3e-7, -4e-7], [3e-7, 2.2e-5, 5e-7], [-4e-7, 5e-7, 1.5e-5]])
    tips = [mk.TipBody(), mk.TipBody(0.03, [0.004, -0.002, 0.015], inertia)]
    in_code = mk.Dynamics(arm, physics, tips, [0.5, -0.2, -9.7], 7)
    rng = np.random.default_rng(31)
    lo, hi = arm.lower_limits, arm.upper_limits
    for q in list(lo + rng.random((8, 6)) * (hi - lo)) + [np.array([0.07, 0.02, -0.03, 0.01, 0.05, 0.0])]:
        np.testing.assert_allclose(from_file.arm.pose(q, 1.6), arm.pose(q, 1.6), rtol=0, atol=1e-14)
        M = in_code.mass_matrix(q)
        np.testing.assert_allclose(from_file.mass_matrix(q), M, rtol=0, atol=1e-12 * np.abs(M).max())
        # Gravity, the stiffnesses, and the limits' penalty beyond them (flagged there).
        with pytest.warns(mk.BeyondLimitsWarning) if not arm.within_limits(q) else contextlib.nullcontext():
            h = in_code.holding_forces(q)
            np.testing.assert_allclose(from_file.holding_forces(q), h, rtol=0, atol=1e-12 * np.abs(h).max())


def test_the_name_is_kept(tmp_path):
    """An arm file's name survives load, save, to_dict, from_dict and pickling; an arm built in Python
    has none until given one."""
    import pickle

    arm = mk.Arm.load(mk.PAPER_PROTOTYPE_FILE)
    assert arm.name.startswith("The paper's prototype")
    arm.save(tmp_path / "again.json")
    assert mk.Arm.load(tmp_path / "again.json").name == arm.name
    assert mk.Arm.from_dict(arm.to_dict()).name == arm.name == arm.to_dict()["name"]
    assert pickle.loads(pickle.dumps(arm)).name == arm.name
    assert mk.Dynamics.load(mk.PAPER_PROTOTYPE_FILE).to_dict()["name"] == arm.name
    plain = mk.prototype_arm()
    assert plain.name == "" and "name" not in plain.to_dict()
    named = mk.Arm(plain.sections, plain.joint_offsets, model="msf11", name="bench arm 2")
    assert named.name == "bench arm 2" and pickle.loads(pickle.dumps(named)).to_dict()["name"] == "bench arm 2"


def test_save_refuses_what_it_cannot_write(tmp_path):
    arm = mk.prototype_arm()
    with pytest.raises(mk.ArmFileError, match="cannot be written"):
        arm.save(tmp_path / "no such folder" / "arm.json")
    with pytest.raises(TypeError):
        arm.save(42)


def test_a_routed_arms_motor_map():
    """A routed arm's motors and its sections' own pulls: mu = M d, the same poses either way."""
    rng = np.random.default_rng(11)
    routed = mk.Arm(SECTIONS["tendon_pairs"], np.stack([rz(0.4), rz(1.1, 0.003)]), tilted(rng), model="exact",
                    routed=True)
    chain = mk.Arm(routed.sections, routed.joint_offsets, routed.base, model="exact")
    M = routed.motor_map
    assert M.shape == (4, 4) and np.array_equal(np.diag(M), np.ones(4)) and not np.triu(M, 1).any()
    assert M[2:, :2].any()  # the distal section's tendons run through the proximal one
    mu = random_joints(routed, rng, rows=20)
    d = routed.section_joints(mu)
    np.testing.assert_allclose(routed.motor_joints(d), mu, atol=1e-15)
    np.testing.assert_allclose(d, mu @ np.linalg.inv(M).T, atol=1e-15)
    np.testing.assert_allclose(routed.pose(mu), chain.pose(d), atol=1e-15)
    np.testing.assert_allclose(routed.section_joints(mu[0]), d[0], atol=0)
    assert np.array_equal(chain.motor_map, np.eye(4)) and np.array_equal(chain.section_joints(d), d)
    with pytest.raises(ValueError):
        routed.section_joints(np.full(4, np.nan))
    with pytest.raises(ValueError):
        routed.section_joints(np.zeros(3))


def test_the_pull_signs_agree_as_documented():
    """A TendonPairs pull q is a shortening of its tendon; ActuatorLayout's displacement of that tendon is -q."""
    r = 0.008
    section = mk.TendonPairsParameters(length=0.12, radius=r, max_pull=0.012)
    arm = mk.Arm([section], model="exact")
    q = np.array([0.004, -0.002])
    b = mk.section_configuration(arm.tip_pose(q)).b
    d = mk.ActuatorLayout.evenly_spaced(4, r).displacements(b)
    np.testing.assert_allclose(d, [-q[0], -q[1], q[0], q[1]], atol=1e-15)
    assert arm.tip_pose(q)[0, 3] > 0  # pulled at 0 degrees: bent towards +x
