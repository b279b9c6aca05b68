"""The example of docs/python.md runs as written and draws its figure."""
import os
import re
import subprocess
import sys

from conftest import ROOT, SCENARIO_DIR


def test_docs_example_runs_and_writes_the_png(tmp_path):
    text = (ROOT / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has no python block"
    (tmp_path / "example.py").write_text(blocks[0])
    (tmp_path / "scenarios").symlink_to(SCENARIO_DIR)  # the example runs from the repository root
    r = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, capture_output=True, text=True,
                       env=dict(os.environ))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "verify: PASS" in r.stdout
    png = tmp_path / "thesis-com-dcm-vrp.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
