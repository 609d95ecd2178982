"""One vocabulary across commands: every command's parser is listed flag by flag, and a
setting two commands share has one flag (its name), no flag names two settings, and the
older names (`--noise`, `--soak-noise`, `--threads`, ...) are aliases that land on their
setting's dest. A command that grew its own `--noise` beside another's `--observation-noise`
fails here."""
import argparse
import re

import pytest

from cpgwalk.cli import build_parser
from cpgwalk.cli.flags import GIVEN, flag_name
from cpgwalk.settings_flags import _Store, _Switch

# The older names of shared settings, kept as aliases for a release: each must mean its
# setting in every command that takes it (and no command may give it another meaning).
OLD_NAMES = {
    "--noise": "observation_noise", "--soak-noise": "observation_noise",
    "--push": "push_force_n", "--forces": "push_force_n", "--soak-force": "push_force_n",
    "--threads": "num_threads", "--soak-threads": "num_threads",
    "--envs": "num_envs", "--soak-envs": "num_envs",
    "--soak-seed": "seed", "--seeds": "seed",
    "--scenarios": "scenario",
    "--physics": "physics_preset", "--presets": "physics_preset",
    "--algorithms": "algorithm",
    "--soak-steps": "total_steps",
}


def commands() -> dict[str, argparse.ArgumentParser]:
    """Every command's parser, by its words ("train", "study run")."""
    found = {}

    def walk(parser, words):
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not subs and words:
            found[" ".join(words)] = parser
        for sub in subs:
            for name, p in sub.choices.items():
                walk(p, words + [name])
    walk(build_parser(), [])
    return found


def flag_actions(parser):
    return [a for a in parser._actions if a.option_strings and not isinstance(a, argparse._HelpAction)]


def canonical(action) -> str:
    """The setting's own flag: the first one (the rest are aliases and the --no- switch)."""
    return action.option_strings[0]


COMMANDS = commands()


def test_every_command_is_listed():
    assert {"demo", "bench", "figure", "export-policy", "train", "play", "sweep", "evaluate", "compare",
            "compare-tables", "report", "symmetry", "curve", "manifest", "study run", "study status"} <= set(COMMANDS)


def test_every_flag_is_generated_from_a_settings_dataclass():
    """No command declares a flag by hand (`ap.add_argument("--x", ...)`): each comes from
    a settings field (`add_settings_flags`), the analysis commands' too; positional
    arguments may stay argparse's."""
    hand_written = [(cmd, canonical(a)) for cmd, p in COMMANDS.items() for a in flag_actions(p)
                    if not isinstance(a, (_Store, _Switch))]
    assert hand_written == [], hand_written


def test_a_flag_is_named_after_its_setting():
    bad = [(cmd, canonical(a), a.dest) for cmd, p in COMMANDS.items() for a in flag_actions(p)
           if canonical(a) != flag_name(a.dest)]
    assert bad == [], bad


def test_a_setting_shared_by_commands_has_one_flag():
    flags: dict[str, dict[str, str]] = {}  # setting -> {command: its flag}
    for cmd, p in COMMANDS.items():
        for a in flag_actions(p):
            flags.setdefault(a.dest, {})[cmd] = canonical(a)
    shared = {dest: by_cmd for dest, by_cmd in flags.items() if len(by_cmd) > 1}
    # The settings the issue named are among the shared ones, each under its one name.
    for dest, commands_ in {"observation_noise": {"train", "evaluate", "play", "bench"},
                            "seed": {"train", "evaluate", "play", "demo", "bench", "sweep", "symmetry"},
                            "seconds": {"demo", "bench", "play", "symmetry"},
                            "out": {"figure", "export-policy", "push-forensics", "symmetry", "curve"},
                            "out_dir": {"sweep", "report"},
                            "num_threads": {"train", "evaluate", "bench"},
                            "num_envs": {"train", "evaluate", "bench", "sweep"},
                            "physics_preset": {"train", "evaluate", "play", "bench"},
                            "scenario": {"train", "evaluate", "play", "demo", "sweep"},
                            "push_force_n": {"train", "evaluate", "play", "bench"},
                            "policy": {"play", "evaluate"}, "json": {"bench", "evaluate", "play", "demo"},
                            "quiet": {"train", "evaluate"}, "ray": {"train", "evaluate", "sweep"}}.items():
        assert commands_ <= set(shared[dest]), (dest, shared.get(dest))
    for dest, by_cmd in shared.items():
        assert set(by_cmd.values()) == {flag_name(dest)}, (dest, by_cmd)


def vocabulary_faults(parsers: dict) -> list:
    """(flag, {setting: commands}) of each flag naming two settings, or an older name not
    meaning its setting."""
    meaning: dict[str, dict[str, set]] = {}  # flag (own or alias) -> {setting: commands}
    for cmd, p in parsers.items():
        for a in flag_actions(p):
            for flag in a.option_strings:
                meaning.setdefault(flag, {}).setdefault(a.dest, set()).add(cmd)
    faults = [(flag, m) for flag, m in meaning.items() if len(m) > 1]
    faults += [(old, meaning.get(old)) for old, dest in OLD_NAMES.items()
               if old in meaning and set(meaning[old]) != {dest}]
    return faults


def test_no_flag_names_two_settings():
    assert vocabulary_faults(COMMANDS) == []


def test_the_older_names_are_still_accepted():
    accepted = {flag for p in COMMANDS.values() for a in flag_actions(p) for flag in a.option_strings}
    assert set(OLD_NAMES) <= accepted, set(OLD_NAMES) - accepted


def test_a_command_with_its_own_noise_flag_is_a_fault():
    """The check is a real one: a command that declares `--noise` as a setting of its own
    (beside the shared --observation-noise, or alone) is caught."""
    beside = argparse.ArgumentParser()
    beside.add_argument("--observation-noise", type=float)
    beside.add_argument("--noise", type=float)
    alone = argparse.ArgumentParser()
    alone.add_argument("--noise", type=float)
    assert {f for f, _ in vocabulary_faults({**COMMANDS, "new": beside})} == {"--noise"}
    assert {f for f, _ in vocabulary_faults({"new": alone})} == {"--noise"}


def test_an_old_name_is_an_alias_in_the_help():
    for cmd, p in COMMANDS.items():
        for a in flag_actions(p):
            for old in set(a.option_strings) & set(OLD_NAMES):
                assert f"{old}: alias of {canonical(a)}, to be removed in a release" in a.help, (cmd, old)


@pytest.mark.parametrize("argv,dest,value", [
    (["play", "--noise", "0.2"], "observation_noise", 0.2),
    (["play", "--observation-noise", "0.2"], "observation_noise", 0.2),
    (["play", "--push", "300"], "push_force_n", 300.0),
    (["play", "--physics", "anchor"], "physics_preset", "anchor"),
    (["evaluate", "--noise", "0.2"], "observation_noise", 0.2),
    (["evaluate", "--forces", "0", "300"], "push_force_n", [0.0, 300.0]),
    (["evaluate", "--scenarios", "a", "b"], "scenario", ["a", "b"]),
    (["evaluate", "--threads", "2"], "num_threads", 2),
    (["bench", "--soak-noise", "0.2"], "observation_noise", 0.2),
    (["bench", "--soak-seed", "7"], "seed", 7),
    (["bench", "--soak-envs", "2"], "num_envs", 2),
    (["bench", "--envs", "2"], "num_envs", 2),
    (["bench", "--soak-threads", "1"], "num_threads", 1),
    (["bench", "--soak-steps", "2000"], "total_steps", 2000),
    (["bench", "--soak-force", "200"], "push_force_n", 200.0),
    (["bench", "--presets", "default"], "physics_preset", ["default"]),
    (["sweep", "--seeds", "0", "1"], "seed", [0, 1]),
    (["sweep", "--algorithms", "ppo"], "algorithm", ["ppo"]),
    (["train", "--threads", "2"], "num_threads", 2),
])
def test_aliases_resolve_to_the_settings_dest(argv, dest, value):
    args = build_parser().parse_args(argv)
    assert getattr(args, dest) == value
    assert getattr(args, GIVEN)[dest] == argv[1]  # an error can name the flag as typed


def _doc_commands(text: str) -> list[tuple[str, list[str]]]:
    """(command, its flags) of each `cpgwalk COMMAND ...` in a doc's code: inline spans and
    fenced shell lines (a line ending in a backslash continues)."""
    from test_docs import _code
    joined = "\n".join(_code(text)).replace("\\\n", " ")
    found = []
    for line in joined.splitlines():
        for part in re.split(r"\|\||&&|[|;]|\(cd ", line):  # one command each
            m = re.search(r"(?:^|\s)cpgwalk ([a-z][a-z-]*)((?: [a-z]+)?)(.*)", part)
            if not m:
                continue
            words = m.group(1) + ((" " + m.group(2).strip()) if f"{m.group(1)} {m.group(2).strip()}" in COMMANDS else "")
            found.append((words, re.findall(r"(?:^|\s)(--[a-z][a-z0-9-]*)", part[m.end(1):])))
    return found


def test_every_flag_a_doc_shows_exists():
    from test_docs import DOCS, RECORDS
    missing = []
    for doc in DOCS:
        if doc in RECORDS or "tracks" in doc.parts:
            continue
        for command, flags in _doc_commands(doc.read_text()):
            if command not in COMMANDS:
                continue  # test_docs checks the commands
            accepted = {s for a in COMMANDS[command]._actions for s in a.option_strings}
            missing += [(doc.name, command, f) for f in flags if f not in accepted]
    assert missing == [], missing


@pytest.mark.parametrize("flag", ["--push-force-n", "--forces"])
def test_an_error_names_the_flag_as_typed(flag, capsys):
    from cpgwalk import cli
    assert cli.main(["evaluate", "--policy", "baseline", flag, "-300"]) == 2
    assert f"cpgwalk: error: {flag}: a push force must be finite and >= 0 N, got -300.0" in capsys.readouterr().err


def test_symmetry_takes_the_64_bit_seed_of_the_other_commands():
    assert build_parser().parse_args(["symmetry", "p.pt", "--seed", str(2 ** 64 - 1)]).seed == 2 ** 64 - 1
    for bad in ["-1", str(2 ** 64)]:
        with pytest.raises(SystemExit):
            build_parser().parse_args(["symmetry", "p.pt", "--seed", bad])


def test_the_analysis_commands_read_as_before():
    """The command lines the docs show parse to the values the analysis modules read
    (repeated flags add up, a flag not given is its setting's default)."""
    from pathlib import Path

    from cpgwalk.analysis import study_report, symmetry, validation_curve
    from cpgwalk.settings_flags import apply_defaults
    args = build_parser().parse_args(["report", "--run", "ppo=a", "--run", "ppo+psl=b", "--out-dir", "o"])
    apply_defaults(args, study_report.ReportSettings)
    assert (args.run, args.out_dir, args.steps, args.threshold, args.smooth, args.symmetry, args.evaluation) == \
        (["ppo=a", "ppo+psl=b"], Path("o"), 5_000_000, 4.0, 10, None, None)
    args = build_parser().parse_args(["curve", "--run", "r1", "--run", "r2", "--validation", "v.jsonl",
                                      "--out", "c.png"])
    apply_defaults(args, validation_curve.CurveSettings)
    assert (args.run, args.validation, args.point, args.out) == \
        ([Path("r1"), Path("r2")], [Path("v.jsonl")], [], Path("c.png"))
    args = build_parser().parse_args(["symmetry", "a.pt", "b.pt", "--out", "s.json"])
    apply_defaults(args, symmetry.SymmetrySettings)
    assert (args.policies, args.seconds, args.gait_seconds, args.seed, args.out) == \
        ([Path("a.pt"), Path("b.pt")], 30.0, 120.0, 123, Path("s.json"))
    args = build_parser().parse_args(["compare", "--reference", "baseline", "x.jsonl", "y.jsonl"])
    assert (args.reference, args.files) == ("baseline", ["x.jsonl", "y.jsonl"])
    for argv in (["report", "--out-dir", "o"], ["curve", "--run", "r", "--out", "c.png"], ["compare", "x.jsonl"]):
        with pytest.raises(SystemExit):  # still required
            build_parser().parse_args(argv)
