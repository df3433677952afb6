# docs/examples/python/section4.py: the order-6 theory over test1's 30 orbital periods
# against deprit compare's reference integration, plotted into a PNG.
import subprocess
import sys

import pytest


def test_section4_example(cli, source_dir, tmp_path):
    pytest.importorskip("matplotlib")
    script = source_dir / "docs" / "examples" / "python" / "section4.py"
    run = subprocess.run([sys.executable, str(script), "--deprit", cli, "--out", str(tmp_path),
                          "--periods", "30", "--samples", "600"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "mu (rad)" in run.stdout
    png = tmp_path / "errors.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10000
