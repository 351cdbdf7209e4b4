"""The tour runs as a script, and the notebook holds the same cells."""

import json
import pathlib
import re
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def script_cells():
    src = (EXAMPLES / "tour.py").read_text()
    body = src[src.index("# %%"):]
    parts = re.split(r"^# %%(.*)$", body, flags=re.M)
    cells = []
    for marker, text in zip(parts[1::2], parts[2::2]):
        text = text.strip("\n")
        if marker.strip() == "[markdown]":
            text = "\n".join(l[2:] if l.startswith("# ") else l.lstrip("#") for l in text.splitlines())
            cells.append(("markdown", text))
        else:
            cells.append(("code", text))
    return cells


def test_notebook_has_the_script_cells():
    nb = json.loads((EXAMPLES / "tour.ipynb").read_text())
    got = [(c["cell_type"], "".join(c["source"])) for c in nb["cells"]]
    assert got == script_cells()


def test_tour_runs(tmp_path):
    out = subprocess.run([sys.executable, str(EXAMPLES / "tour.py")], cwd=tmp_path,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert "found: True" in out.stdout
