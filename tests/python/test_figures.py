"""`cpgwalk figure trajectories`: the engine-alone trace behind it and the PNG it writes."""
import json
import subprocess
import sys

import numpy as np
import pytest

import cpgwalk
from cpgwalk.viz.walk_trace import trace_walk

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_trace_records_four_alternating_steps_at_the_commanded_speed():
    trace = trace_walk(0.2, 0.05, 0.0, steps=4)
    assert len(trace.steps) == 4
    swings = [s.swing_foot for s in trace.steps]
    assert swings[0] != swings[1] and swings[0] == swings[2] and swings[1] == swings[3]
    assert trace.t_s[0] == pytest.approx(0.0, abs=trace.dt_s) and trace.steps[0].start_s == 0.0
    assert trace.duration_s == pytest.approx(4 * 0.3)
    np.testing.assert_allclose(trace.mean_com_velocity_mps(), [0.2, 0.05], rtol=0.03)
    assert trace.com_m.shape == (len(trace.t_s), 2) and trace.right_foot.shape == (len(trace.t_s), 4)
    # Each foot lifts during its own swing only, to the commanded height.
    for s in trace.steps:
        foot = trace.right_foot if s.swing_foot == cpgwalk.Foot.RIGHT else trace.left_foot
        inside = (trace.t_s > s.start_s) & (trace.t_s < s.start_s + s.plan.duration_s)
        assert foot[inside, 2].max() == pytest.approx(trace.command.step_height_m, rel=0.15)


def test_trace_rejects_velocities_beyond_the_command_limits():
    with pytest.raises(ValueError, match="step_length_m"):
        trace_walk(2.0, 0.0, 0.0)


@pytest.mark.slow  # draws the trajectories figure in a console process (50 s on a loaded machine)
def test_figure_command_writes_a_png(tmp_path):
    out = tmp_path / "sub" / "trajectories.png"
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "figure", "trajectories", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["out"] == str(out) and summary["steps"] == 4
    np.testing.assert_allclose(summary["mean_com_velocity_mps"], summary["commanded_velocity_mps"], rtol=0.03)
    data = out.read_bytes()
    assert data.startswith(PNG_MAGIC) and len(data) > 20_000


def test_figure_command_needs_out():
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "figure", "trajectories"], capture_output=True, text=True)
    assert r.returncode == 2 and "--out" in r.stderr
