"""docs/examples/s2_vs_alpha.py runs, writes its PNG and gives physical numbers."""
import os
import runpy

import numpy as np

from conftest import SOURCE_DIR

EXAMPLE = os.path.join(SOURCE_DIR, "docs", "examples", "s2_vs_alpha.py")


def test_s2_vs_alpha_example(tmp_path):
    png = tmp_path / "s2.png"
    example = runpy.run_path(EXAMPLE, run_name="example")
    s2 = example["main"](["s2_vs_alpha.py", str(png)])
    assert png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000
    low, high = s2[0.01], s2[1.0]
    assert len(low) == len(example["ALPHAS"]) == 7
    assert np.all((low > 0) & (low < 1)) and np.all((high > 0) & (high < 1))
    # less friction, stronger alignment (the DEM's trend the table is calibrated on)
    assert np.all(low > high)
    # longer grains align more
    assert low[-1] > low[0] and high[-1] > high[0]
