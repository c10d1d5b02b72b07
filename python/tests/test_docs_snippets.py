"""Every Python block in README.md and docs/ runs as written, in a folder holding the `my_arm.json` the
pages speak of (docs/arm_file.md's schema example, a routed tendon arm). Where a block uses names its
page's prose defines (a recording, a tracker's frames, M models), the preamble below makes them as the
prose says; nothing in a block is changed."""

import re
from pathlib import Path

import numpy as np
import pytest

import modalkin as mk

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def python_blocks():
    for page in PAGES:
        for n, block in enumerate(re.findall(r"^```python\n(.*?)^```", page.read_text(), re.S | re.M)):
            yield pytest.param(page.name, block, id=f"{page.name}:{n + 1}")


def schema_example():
    text = (ROOT / "docs" / "arm_file.md").read_text()
    return re.search(r"## The schema, version 1\n\n```json\n(.*?)```", text, re.S).group(1)


def tracker_frames(arm, rng):
    """What docs/sensing.md's block reads: the section tips seen by a tracker (T_tips, in its own frame
    T_world_tracker), and a recording of such frames."""
    T_world_tracker = np.eye(4)
    T_world_tracker[:3, 3] = [0.3, -0.1, 0.2]
    tips = np.arange(1, arm.num_sections + 1, dtype=float)

    def seen(q):  # each section's own tip frame, before the offset that follows it
        at_tips = arm.pose(np.tile(q, (arm.num_sections, 1)), tips, frame=mk.JointFrame.before_offset)
        return np.linalg.inv(T_world_tracker) @ at_tips

    q = arm.project_to_limits(rng.uniform(arm.lower_limits, arm.upper_limits))
    recording = [seen(arm.project_to_limits(q + 1e-3 * k)) for k in range(3)]
    return dict(T_tips=seen(q), T_world_tracker=T_world_tracker, recording=recording)


def preamble(page, block):
    """The names a block takes from its page's prose."""
    names = {}
    if "T_tips" in block:
        names.update(tracker_frames(mk.Arm.load("my_arm.json"), np.random.default_rng(0)))
    if "simulate_on_ray" in block:
        pytest.importorskip("ray", reason="Ray is optional (python/requirements-ray.txt)")
        dyn = mk.prototype_dynamics(mk.prototype_arm(model="msf11"))
        names.update(models=[dyn] * 4, q0=np.full((4, 9), 0.02), tau=np.full(9, 21.0))
    return names


@pytest.mark.parametrize("page, block", python_blocks())
def test_a_python_block_runs_as_written(page, block, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "my_arm.json").write_text(schema_example())
    namespace = preamble(page, block)
    try:
        exec(compile(block, f"{page} block", "exec"), namespace)
    finally:
        if "simulate_on_ray" in block:
            import ray

            ray.shutdown()


def test_every_page_with_python_is_covered():
    pages = {p.values[0] for p in python_blocks()}
    assert {"README.md", "arm_file.md", "python.md", "sensing.md", "your_arm.md"} <= pages
