"""An editable install (`./scripts/setup.sh --test --editable`, or `pip install -e .`):
the Python modules are the files of python/trainer, so an edit there is live in the next
interpreter without reinstalling; the compiled module and the assets come from the
install tree. Skipped when the package is installed as a wheel (the default set-up)."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

import cpgwalk

SOURCE = Path(__file__).resolve().parents[2] / "python" / "trainer"
EDITABLE = Path(cpgwalk.__file__).resolve().parent == SOURCE


@pytest.mark.skipif(not EDITABLE, reason="cpgwalk is installed as a wheel, not editable from this tree "
                    "(./scripts/setup.sh --test --editable)")
def test_python_edits_are_live_without_reinstalling():
    import cpgwalk.rl.trainer
    assert Path(cpgwalk.rl.trainer.__file__).resolve().is_relative_to(SOURCE)
    assert Path(cpgwalk._core.__file__).resolve().parent != SOURCE  # built, in the install tree
    assert Path(cpgwalk.coman_urdf()).is_file()
    probe = SOURCE / f"_editable_probe_{os.getpid()}.py"
    code = f"import cpgwalk.{probe.stem} as p; print(p.VALUE)"
    try:
        for value in ("1", "2"):  # a new module, then an edit of it
            probe.write_text(f"VALUE = {value}\n")
            r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
            assert r.stdout.strip() == value
    finally:
        probe.unlink(missing_ok=True)
