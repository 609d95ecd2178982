"""The main job's output (`cpgwalk play`, which scripts/demo.sh runs): a few sentences on
stdout for a person, a progress bar on stderr while the episode runs (a few lines when
stderr is a log, not a terminal), and the summary as JSON only with --json."""
import io
import json
import subprocess
import sys

from cpgwalk.cli.play import EpisodeProgress, human_summary


def play(*flags):
    return subprocess.run([sys.executable, "-m", "cpgwalk", "play", "--policy", "baseline", "--scenario", "a",
                           "--seconds", "4", *flags], capture_output=True, text=True, timeout=600)


def test_play_prints_sentences_and_a_few_progress_lines():
    r = play()
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith("Played policy baseline in scenario a (seed 0, physics ")
    assert lines[1] in ("COMAN stayed up for the whole 4.0 s.",) or lines[1].startswith("COMAN fell after ")
    assert lines[2].startswith("It walked ") and " per second)." in lines[2]
    assert "{" not in r.stdout
    # stderr is a pipe here: a line per quarter of the episode, not one per step.
    bars = [x for x in r.stderr.splitlines() if "sim s" in x]
    assert 1 <= len(bars) <= 4 and bars[-1].startswith("[") and "4/4 sim s" in bars[-1], r.stderr


def test_play_json_is_the_summary_as_before():
    r = play("--json", "--push-force-n", "100", "--observation-noise", "0.05")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["policy"] == "baseline" and s["push_force_n"] == 100.0 and s["observation_noise"] == 0.05
    assert s["episode_s"] > 0 and {"fell", "reward", "path_m", "steps", "physics_preset"} <= set(s)
    # The older names give the same episode (the simulator is deterministic).
    old = play("--json", "--push", "100", "--noise", "0.05")
    assert json.loads(old.stdout) == s


def test_the_summary_names_a_fall_pushes_and_noise():
    s = {"policy": "shipped", "scenario": "d", "seed": 3, "physics_preset": "dt200_rows", "push_force_n": 300.0,
         "observation_noise": 0.1, "episode_s": 12.34, "fell": True, "fall_reason": "base too low",
         "reward": 5.0, "reward_per_s": 0.405, "objectives_conquered": 2, "path_m": 3.21, "replay": "r.html"}
    assert human_summary(s) == (
        "Played policy shipped in scenario d (seed 3, physics dt200_rows, pushed with 300 N every 4 s, "
        "observation noise ±10 %).\nCOMAN fell after 12.3 s (base too low).\n"
        "It walked 3.21 m, conquered 2 objective(s) and earned a reward of 5.0 (0.41 per second).\n"
        "Replay: r.html (open it in a browser).")


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_on_a_terminal_the_bar_is_redrawn_in_place_each_simulated_second():
    out = Terminal()
    progress = EpisodeProgress(3.0, stream=out)
    for i in range(1, 301):
        progress(i * 0.01)
    progress.close()
    text = out.getvalue()
    assert text.count("\r") == 3 and text.endswith("\n") and "3/3 sim s" in text
