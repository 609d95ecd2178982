"""`cpgwalk figure trajectories`: the paper's Fig. "traj", the walk engine's reference
trajectories for a four-step walk, recomputed from this engine alone (no physics).

Thick lines are the oscillator outputs (right foot red, left foot blue; COM and ZMP in
the colour of the foot swinging during that step); dashed lines are the terms
A_n sin(n beta t + phi_n) of each step's oscillators, evaluated in C++ through
PfsOscillator.term_values; red and blue bands mark when the right or left foot moves.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import _core
from .walk_trace import WARMUP_STEPS, WalkTrace, trace_walk

RIGHT, LEFT = "tab:red", "tab:blue"
PAPER_VELOCITY = (0.2, 0.05, 0.0)  # vx (m/s), vy (m/s), vtheta (rad/s) of the paper's figure


def _colour(foot: _core.Foot) -> str:
    return RIGHT if foot == _core.Foot.RIGHT else LEFT


def _shade_swings(ax, trace: WalkTrace) -> None:
    for s in trace.steps:
        ax.axvspan(s.start_s + s.plan.single_support_begin_s, s.start_s + s.plan.single_support_end_s,
                   color=_colour(s.swing_foot), alpha=0.12, lw=0)


def _dashed_terms(ax, osc: _core.PfsOscillator, t0: float, local_t: np.ndarray, offset: float,
                  colour: str) -> None:
    """Every term of one oscillator over one window; term 0 (the constant) carries the
    offset of the frame it lives in, so that the dashed terms add up to the thick output."""
    terms = osc.term_values(local_t)
    terms[0] += offset
    for n in range(terms.shape[0]):
        ax.plot(t0 + local_t, terms[n], ls="--", lw=0.8, color=colour, alpha=0.75)


def _com_zmp_panel(ax, trace: WalkTrace, axis: int, kind: str) -> None:
    """COM or ZMP along x (axis 0) or y (axis 1): output per step, its terms, footsteps."""
    name = "xy"[axis]
    samples = trace.com_m if kind == "COM" else trace.zmp_m
    for s in trace.steps:
        p = s.plan
        osc = getattr(p, f"{kind.lower()}_{name}")
        local_t = np.linspace(0.0, p.duration_s, 61)
        # The COM/ZMP series live in the support-foot frame; with vtheta = 0 it is the plan
        # frame shifted to the support foot.
        support = np.array([p.support.x_m, p.support.y_m]) - trace.origin
        _dashed_terms(ax, osc, s.start_s, local_t, support[axis], _colour(s.swing_foot))
        inside = (trace.t_s >= s.start_s - 1e-9) & (trace.t_s <= s.start_s + p.duration_s + 1e-9)
        ax.plot(trace.t_s[inside], samples[inside, axis], lw=2.6, color=_colour(s.swing_foot))
        if kind == "ZMP":
            ax.hlines(support[axis], s.start_s, s.start_s + p.duration_s, color="k", lw=1.2)
            target = np.array([p.swing_target.x_m, p.swing_target.y_m]) - trace.origin
            ax.plot(s.start_s + p.single_support_end_s, target[axis], "o", mfc="none", mec="k", ms=6)
    if kind == "ZMP":
        # Why the dashed ZMP terms dwarf the output: the LIPM scales each COM term by
        # 1 + (n beta / omega0)^2, and the large high-harmonic terms cancel each other.
        p = trace.steps[0].plan
        gain = 1.0 + (p.com_x.harmonics * p.com_x.beta_rad_s / p.omega0_rad_s) ** 2
        ax.text(0.01, 0.02, f"terms = COM terms x (1 + (n beta/omega0)^2), up to {gain:.0f}x at "
                f"n = {p.com_x.harmonics}", transform=ax.transAxes, fontsize=8, color="0.3")
    ax.set_ylabel(f"{kind} {name} (m)")


def _swing_panel(ax, trace: WalkTrace, column: int, label: str, unit: str) -> None:
    """One swing-foot oscillator (X, Y, Z or theta): both feet's outputs and the terms."""
    ax.plot(trace.t_s, trace.right_foot[:, column], lw=2.6, color=RIGHT)
    ax.plot(trace.t_s, trace.left_foot[:, column], lw=2.6, color=LEFT)
    osc_name = ("swing_x", "swing_y", "swing_z", "swing_yaw")[column]
    for s in trace.steps:
        p = s.plan
        tau = np.linspace(0.0, p.single_support_end_s - p.single_support_begin_s, 41)
        support = (p.support.x_m - trace.origin[0], p.support.y_m - trace.origin[1], 0.0, p.support.yaw_rad)
        _dashed_terms(ax, getattr(p, osc_name), s.start_s + p.single_support_begin_s, tau, support[column],
                      _colour(s.swing_foot))
    ax.set_ylabel(f"foot {label} ({unit})")


def _arm_panel(ax, trace: WalkTrace) -> None:
    ax.plot(trace.t_s, trace.arm_rad[:, 0], lw=2.6, color=RIGHT)
    ax.plot(trace.t_s, trace.arm_rad[:, 1], lw=2.6, color=LEFT)
    for s in trace.steps:
        p = s.plan
        tau = np.linspace(0.0, p.single_support_end_s - p.single_support_begin_s, 41)
        # The arm oscillator drives the swing side's shoulder; the other shoulder mirrors it.
        _dashed_terms(ax, p.arm, s.start_s + p.single_support_begin_s, tau, 0.0, _colour(s.swing_foot))
    ax.set_ylabel("arm A: shoulder pitch swing (rad)")


def plot_trajectories(trace: WalkTrace, out: str | Path, title: str | None = None) -> Path:
    """Draws the nine panels and writes a PNG; returns its path."""
    from matplotlib.figure import Figure  # no pyplot: no GUI backend, safe in threads
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig = Figure(figsize=(15, 10.5), dpi=110, layout="constrained")
    axes = fig.subplots(3, 3, sharex=True)
    _com_zmp_panel(axes[0, 0], trace, 0, "COM")
    _com_zmp_panel(axes[0, 1], trace, 1, "COM")
    _arm_panel(axes[0, 2], trace)
    _com_zmp_panel(axes[1, 0], trace, 0, "ZMP")
    _com_zmp_panel(axes[1, 1], trace, 1, "ZMP")
    _swing_panel(axes[1, 2], trace, 3, "theta", "rad")
    _swing_panel(axes[2, 0], trace, 0, "X", "m")
    _swing_panel(axes[2, 1], trace, 1, "Y", "m")
    _swing_panel(axes[2, 2], trace, 2, "Z", "m")
    for ax in axes.flat:
        _shade_swings(ax, trace)
        ax.grid(alpha=0.3)
        ax.set_xlim(0.0, trace.duration_s)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    handles = [Line2D([], [], color=RIGHT, lw=2.6, label="output, right foot"),
               Line2D([], [], color=LEFT, lw=2.6, label="output, left foot"),
               Line2D([], [], color="grey", ls="--", lw=0.8, label="oscillator terms (colour of the moving foot)"),
               Patch(color=RIGHT, alpha=0.12, label="right foot moving"),
               Patch(color=LEFT, alpha=0.12, label="left foot moving"),
               Line2D([], [], color="k", lw=1.2, marker="o", mfc="none", label="planned footsteps")]
    fig.legend(handles=handles, loc="outside lower center", ncol=6, frameon=False)
    if title:
        fig.suptitle(title)
    path = Path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def trajectories_figure(out: str | Path, steps: int = 4, warmup_steps: int = WARMUP_STEPS,
                        dt_s: float = _core.ENGINE_UPDATE_PERIOD_S) -> dict:
    """The paper's example walk, written to `out`; returns a summary of what was drawn."""
    vx, vy, vtheta = PAPER_VELOCITY
    trace = trace_walk(vx, vy, vtheta, steps=steps, warmup_steps=warmup_steps, dt_s=dt_s)
    c = trace.command
    title = (f"Walk engine alone, {steps} steps at vx = {vx} m/s, vy = {vy} m/s, vtheta = {vtheta} rad/s: "
             f"W = [{c.step_length_m:.3f} m, {c.step_width_m:.3f} m, {c.step_height_m:.3f} m, "
             f"{c.rotation_rad:.2f} rad, {c.duration_s:.2f} s]\n"
             f"after {warmup_steps} warm-up steps of the command filter; dt = {dt_s * 1e3:g} ms; "
             f"x, y from the feet midpoint at t = 0")
    path = plot_trajectories(trace, out, title)
    v = trace.mean_com_velocity_mps()
    return {"out": str(path), "steps": len(trace.steps), "warmup_steps": warmup_steps,
            "step_duration_s": c.duration_s, "mean_com_velocity_mps": [float(v[0]), float(v[1])],
            "commanded_velocity_mps": [vx, vy]}
