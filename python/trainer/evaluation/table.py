"""Table I of the paper, in its layout: ours beside the paper's figures (Markdown)."""
from __future__ import annotations

from typing import Optional

from ..envs.registry import SCENARIO_LETTERS
from ..paths import BASELINE, POLICY_NAMES, SHIPPED_POLICIES
from .pushes import PUSH_FALL_WINDOW_S, paper_falls_per_push
from .settings import force_label, short_names

# Table I (label tb:results) of the paper, "Results comparison for each simulated
# scenarios": (t in s, r/t) per scenario, 1000 episodes per configuration, 1000 s cap,
# pushes every 4 s for 25 ms, +-10 % observation noise. None: the paper's "-" (the
# baseline fell at the first push, so the row was left out); the baseline's 400 N row is
# omitted from the paper's table altogether.
PAPER_TABLE_I: dict[tuple[str, int], dict[str, Optional[tuple[float, float]]]] = {
    ("baseline", 0): {"a": (158, 0.46), "b": (1, -0.11), "c": (2, -0.51), "d": (2, -0.30)},
    ("baseline", 300): {"a": (25, 0.42), "b": None, "c": None, "d": None},
    ("ours", 0): {"a": (976, 0.94), "b": (520, 0.84), "c": (35, 0.64), "d": (55, 0.50)},
    ("ours", 300): {"a": (332, 0.90), "b": (97, 0.79), "c": (15, 0.25), "d": (29, 0.45)},
    ("ours", 400): {"a": (55, 0.86), "b": (29, 0.74), "c": (12, 0.28), "d": (20, 0.41)},
}
PAPER_EPISODES = 1000
PAPER_CAP_S = 1000.0


def _fmt_t(x: float) -> str:
    return f"{x:.0f}" if abs(x) >= 10 else f"{x:.1f}"


def _cell(value: Optional[float], ci: Optional[float], paper: Optional[float], kind: str) -> str:
    fmt = _fmt_t if kind == "t" else (lambda v: f"{v:.2f}")
    paper_s = "–" if paper is None else (f"{paper:g}" if kind == "t" else f"{paper:.2f}")
    if value is None:
        return f"– ({paper_s})"
    ours = fmt(value) + (f" ± {fmt(ci)}" if ci is not None else "")
    return f"{ours} ({paper_s})"


def episodes_text(st: dict) -> str:
    text = f"{st['episodes']} episodes per configuration"
    if st.get("episodes_short", 0) > st["episodes"]:
        text += (f", {st['episodes_short']} where the mean duration of the first {st['episodes']} was under "
                 f"{st['short_s']:g} s (those cells say [n={st['episodes_short']}])")
    return text


def policy_labels(policies: list[str]) -> dict[str, str]:
    """Row labels: "Baseline", "Ours (shipped)", else "Ours (<path>)" with the shortest
    trailing part of each policy file's path that tells it from the other files
    (runs/a/policy.pt and runs/b/policy.pt become a/policy.pt and b/policy.pt)."""
    labels = {BASELINE: "Baseline", **{n: p.label for n, p in SHIPPED_POLICIES.items()}}
    labels.update({p: f"Ours ({short})" for p, short in short_names(policies).items()
                   if p not in POLICY_NAMES})
    return labels


def _grid(result: dict):
    """The table's rows in order: (policy, label on its first row else '', force, the row of
    each scenario or None), shared by Table I and the falls table."""
    by = {(r["policy"], r["scenario"], float(r["force_n"])): r for r in result["rows"]}
    policies = list(dict.fromkeys(r["policy"] for r in result["rows"]))
    labels = policy_labels(policies)
    for p in policies:
        forces = list(dict.fromkeys(float(r["force_n"]) for r in result["rows"] if r["policy"] == p))
        for j, f in enumerate(forces):
            yield p, labels[p] if j == 0 else "", f, {s: by.get((p, s, f)) for s in SCENARIO_LETTERS}


# Short names of the fall reasons (envs.FALL_REASONS, from the C++ fall detector) for the
# falls table; a reason not listed here is printed in full.
FALL_SHORT = {"a body other than the feet touched the terrain": "contact", "base tilted too far": "tilt",
              "base too low": "low", "touched the water": "water", "simulation diverged": "diverged"}


def falls_table(result: dict) -> str:
    """Per policy x force x scenario: the falls out of the episodes, by reason."""
    scen = list(SCENARIO_LETTERS)
    lines = ["| | Force | " + " | ".join(f"({s}) falls" for s in scen) + " |", "|---|---|" + "---|" * len(scen)]
    for _, label, f, rows in _grid(result):
        cells = []
        for r in rows.values():
            if r is None:
                cells.append("–")
                continue
            reasons = sorted(r["fall_reasons"].items(), key=lambda kv: (-kv[1], kv[0]))
            why = ", ".join(f"{FALL_SHORT.get(k, k)} {n}" for k, n in reasons)
            cells.append(f"{sum(n for _, n in reasons)} of {r['episodes']}" + (f": {why}" if why else ""))
        lines.append(f"| {label} | {force_label(f)} N | " + " | ".join(cells) + " |")
    legend = ("Falls by reason: contact, a body other than the feet touched the terrain; tilt, the base "
              "tilted more than the limit; low, the base too low above the ground below it; water; diverged. "
              "The other episodes reached the cap.")
    return "\n".join(lines) + "\n\n" + legend + "\n"


def pushes_table(result: dict) -> str:
    """Per pushed policy x force x scenario: pushes survived per episode and the falls per
    push (evaluation/pushes.py), with the paper's model's figure as far as its mean
    durations tell it. Empty if nothing was pushed."""
    scen = list(SCENARIO_LETTERS)
    interval = result["settings"]["push_interval_s"]
    lines = ["| | Force | " + " | ".join(f"({s}) survived/ep | ({s}) falls/push" for s in scen) + " |",
             "|---|---|" + "---|---|" * len(scen)]
    labels, shown = policy_labels(list(dict.fromkeys(r["policy"] for r in result["rows"]))), set()
    for p, _, f, rows in _grid(result):
        if f <= 0:
            continue
        label = "" if p in shown else labels[p]  # on the policy's first pushed row
        shown.add(p)
        kind = "baseline" if p == "baseline" else "ours"
        paper = PAPER_TABLE_I.get((kind, int(f)) if float(f).is_integer() else (kind, f), {})
        cells = []
        for s, r in rows.items():
            if r is None or r.get("falls_per_push") is None:
                cells += ["–", "–"]
                continue
            pv = paper.get(s) if paper else None
            pp = pv and paper_falls_per_push(pv[0], interval)
            cells.append(f"{r['pushes_survived_per_episode']:.1f}")
            cells.append(f"{100 * r['falls_per_push']:.1f} %" + (f" ({100 * pp:.1f} %)" if pp else " (–)"))
        lines.append(f"| {label} | {force_label(f)} N | " + " | ".join(cells) + " |")
    if len(lines) == 2:
        return ""
    legend = (f"Pushes survived per episode (mean) and falls per push: the falls within "
              f"{PUSH_FALL_WINDOW_S:g} s of a push's start over the pushes the episodes met (one every "
              f"{interval:g} s). In parentheses, the paper's model as its mean duration t tells it "
              f"({interval:g} s / t, every episode falling to a push).")
    return "\n".join(lines) + "\n\n" + legend + "\n"


def _engine_note(st: dict) -> str:
    """The engine's step adjustment when the rows ran with it (every row of one table shares it)."""
    if not st.get("step_adjustment_gain"):
        return ""
    return (f", the engine's step adjustment at gain {st['step_adjustment_gain']:g}, deadband "
            f"{st['step_adjustment_deadband_m']:g} m, at most {st['step_adjustment_max_m']:g} m")


def markdown_table(result: dict) -> str:
    """Table I in the paper's layout: rows policy x force, per scenario t (s) and r/t;
    each cell is ours, with the paper's figure in parentheses."""
    st = result["settings"]
    scen = list(SCENARIO_LETTERS)
    lines = [
        "| | Force | " + " | ".join(f"({s}) t (s) | ({s}) r/t" for s in scen) + " |",
        "|---|---|" + "---|---|" * len(scen),
    ]
    for p, label, f, rows in _grid(result):
        kind = "baseline" if p == "baseline" else "ours"
        paper = PAPER_TABLE_I.get((kind, int(f)) if float(f).is_integer() else (kind, f), {})
        cells = []
        for s, r in rows.items():
            pv = paper.get(s) if paper else None
            t_cell = _cell(r and r["mean_duration_s"], r and r["ci95_duration_s"], pv and pv[0], "t")
            if r and r["episodes"] != st["episodes"]:
                t_cell += f" [n={r['episodes']}]"  # topped up (--episodes-short)
            cells.append(t_cell)
            cells.append(_cell(r and r["reward_per_s"], r and r["ci95_reward_per_s"], pv and pv[1], "r"))
        lines.append(f"| {label} | {force_label(f)} N | " + " | ".join(cells) + " |")
    note = (f"Each cell: ours ± 95 % CI (normal approximation, 1.96 s/√n) and, in parentheses, the paper's "
            f"Table I ({PAPER_EPISODES} episodes, {PAPER_CAP_S:.0f} s cap). Ours: {episodes_text(st)}, "
            f"{st['cap_s']:g} s cap, pushes every {st['push_interval_s']:g} s for "
            f"{1000 * st['push_duration_s']:g} ms, observation noise ±{100 * st['noise']:g} %, seed {st['seed']}"
            f"{_engine_note(st)}. – : not evaluated (ours) or left out of the paper's table.")
    pushes = pushes_table(result)
    return "\n".join(lines) + "\n\n" + note + "\n\n" + falls_table(result) + ("\n" + pushes if pushes else "")
