"""The results commands: `cpgwalk compare`, `compare-tables`, `report`, `symmetry`, `curve`, `manifest`,
each the front of one module of cpgwalk.analysis (which declares its flags)."""
from __future__ import annotations

import argparse

from ..analysis import compare, compare_tables, manifest, study_report, symmetry, validation_curve

COMMANDS = {
    "compare": (compare, "policies cell by cell from `cpgwalk evaluate --results` files, with Welch, Fisher and sign tests"),
    "compare-tables": (compare_tables, "two `cpgwalk evaluate --json` tables cell by cell (outside the interval, two-sample z)"),
    "report": (study_report, "a study's runs compared on their training logs (report.md, report.json, evolution.png)"),
    "symmetry": (symmetry, "how symmetric trained policies act and walk (action asymmetry, gait L-R)"),
    "curve": (validation_curve, "the training curve beside the validation curve of a long run"),
    "manifest": (manifest, "write or check a study folder's MANIFEST.sha256"),
}


def add_commands(sub) -> None:
    for name, (module, help_) in COMMANDS.items():
        p = sub.add_parser(name, help=help_, description=module.__doc__,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        module.add_arguments(p)
        p.set_defaults(func=module.run)
