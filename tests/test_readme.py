"""The README's Python examples run as written (each block in a fresh interpreter).

One substitution, in smoke mode only (``AMPHIJAX_SMOKE=1``, as ``make test`` runs): the sweep
example's 10,000 noisy takeoffs become 128, the same program on fewer keys.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
SMOKE_SUBSTITUTIONS = (("sample_keys(0, 10_000)", "sample_keys(0, 128)"),)


def python_blocks() -> list[str]:
    """The README's ```python blocks, in order."""
    return re.findall(r"^```python\n(.*?)^```", README.read_text(encoding="utf-8"), flags=re.S | re.M)


def test_readme_has_python_examples():
    blocks = python_blocks()
    assert len(blocks) >= 2
    assert any("amphijax.takeoff(" in b for b in blocks) and any("sweep(" in b for b in blocks)


@pytest.mark.slow
@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_readme_example_runs(index, tmp_path):
    code = python_blocks()[index]
    if os.environ.get("AMPHIJAX_SMOKE") == "1":
        for old, new in SMOKE_SUBSTITUTIONS:
            code = code.replace(old, new)
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout.strip().splitlines()
    assert out, "the example prints its result"
    if "amphijax.takeoff(" in code:  # the reference lifts off, about 718 m, pitch peak of several degrees
        label, distance, peak = out[0].rsplit(" ", 2)
        assert label == "lifted off"
        assert 600.0 < float(distance) < 850.0 and 0.05 < float(peak) < 0.3
    assert "nan" not in proc.stdout.lower()
    if "sweep(" in code:  # the status fractions are printed first
        assert "'lifted off'" in proc.stdout
