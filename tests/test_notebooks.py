"""Every notebook executes, cell by cell, without error (nbclient, the python3 kernel of this environment)."""

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


# The documentation build executes every notebook, with an error in any cell an error of the build; the suite
# executes the short ones too (averaged_vs_true, 35 s, is left to the build).
@pytest.mark.parametrize("name", sorted(p.name for p in NOTEBOOKS.glob("*.ipynb") if p.name != "averaged_vs_true.ipynb"))
def test_notebook_executes(name, tmp_path):
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    client = NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if "image/png" in o.get("data", {}) or "image/svg+xml" in o.get("data", {})]
    assert len(images) >= 2  # the figures (and the rendered diagram) were produced
