"""The README's quick-start snippet runs as written, from the repository root."""

import math
import re
import subprocess
import sys

from closed_forms import ratios


def python_blocks(markdown):
    return re.findall(r"```python\n(.*?)```", markdown, flags=re.S)


def test_readme_quick_start_runs(repo_root, fmu_path, start_values):
    blocks = python_blocks((repo_root / "README.md").read_text(encoding="utf-8"))
    assert blocks, "README.md has no ```python block"
    code = blocks[0]
    assert "Gearbox.fmu" in code
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=repo_root, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, f"README snippet failed:\n{proc.stderr}"
    printed = proc.stdout.strip().splitlines()
    assert printed, "the snippet printed nothing"
    m = float(printed[-1].split()[0])
    assert math.isfinite(m)
    # it prints the sun-shaft torque under rated load, oscillating about Q1/i_p
    i_p = ratios(start_values)[0]
    assert 0.0 < m < 3.0 * 768.7e3 / i_p
