"""Every notebook run as a person runs it in JupyterLab: an ipykernel kernel started in
``notebooks/`` with ipykernel's own matplotlib backend (the inline one: MPLBACKEND, which tox
sets to Agg, is removed from its environment), the cells in order, after editing the
parameters cell to the registry's smoke values and a temporary output folder. Each figure
cell must display a PNG (an animation cell a GIF), no cell may write to stderr, and the
report's images must resolve from the notebook's folder. Then the notebooks as saved in
notebooks/: no outputs, and the strip command of the README makes a run notebook clean."""

import os
import re
import shlex
import subprocess
import sys

import nbformat
import pytest
from nbclient import NotebookClient

from keeperlab import registry

NOTEBOOKS = registry.NOTEBOOKS
README = registry.REPOSITORY / "README.md"
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")


def with_parameters(notebook, parameters):
    """``notebook`` with its parameters cell's values replaced, as a person would edit them."""
    edited = nbformat.from_dict(notebook)
    cell = next(c for c in edited.cells if "parameters" in c.metadata.get("tags", []))
    cell.source = "\n".join(f"{name} = {value!r}" for name, value in parameters.items())
    return edited


@pytest.fixture(scope="module")
def lab_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("lab")
    environment = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    executed = {}
    for artefact in registry.ARTEFACTS:
        source = nbformat.read(NOTEBOOKS / artefact.notebook, as_version=4)
        declared = registry.notebook_parameters(artefact)
        parameters = {**artefact.smoke, "output_dir": str(out)}
        if "reference_dir" in declared:  # an installed keeperlab cannot find the checkout
            parameters["reference_dir"] = str(registry.REFERENCE)
        notebook = with_parameters(source, parameters)
        NotebookClient(notebook, kernel_name="python3", timeout=900,
                       resources={"metadata": {"path": str(NOTEBOOKS)}}).execute(env=environment)
        executed[artefact.id] = notebook
    return out, executed


def outputs(cell):
    return cell.get("outputs", [])


def test_figure_cells_display_images(lab_run):
    _, executed = lab_run
    for artefact in registry.ARTEFACTS:
        cells = executed[artefact.id].cells
        for tag, kind in (("figure", "png"), ("animation", "gif")):
            tagged = [c for c in cells if tag in c.metadata.get("tags", [])]
            if any(o.endswith(f".{kind}") for o in artefact.outputs):
                assert tagged, f"{artefact.notebook} makes {kind} files but shows none"
            for cell in tagged:
                shown = sum(f"image/{kind}" in o.get("data", {}) for o in outputs(cell))
                assert shown, f"{artefact.notebook}: a {tag} cell showed no image/{kind}:\n{cell.source}"


def test_no_cell_writes_to_stderr_or_shows_a_bare_figure(lab_run):
    _, executed = lab_run
    for artefact in registry.ARTEFACTS:
        for cell in executed[artefact.id].cells:
            for output in outputs(cell):
                assert output.get("name") != "stderr", f"{artefact.notebook}: {output['text']}"
                data = output.get("data", {})
                if str(data.get("text/plain", "")).startswith("<Figure size"):
                    assert "image/png" in data, f"{artefact.notebook}: a figure shown as text"


def test_report_images_resolve_from_the_notebook(lab_run):
    out, executed = lab_run
    for artefact_id in ("report", "validation"):
        shown = [o["data"]["text/markdown"] for c in executed[artefact_id].cells
                 for o in outputs(c) if "text/markdown" in o.get("data", {})]
        images = IMAGE.findall(shown[-1])
        assert images
        for target in images:
            path = (NOTEBOOKS / target).resolve()
            assert path.is_file() and path.is_relative_to(out), target


def test_tables_show_without_row_index(lab_run):
    _, executed = lab_run
    shown = [o["data"]["text/markdown"] for c in executed["study1"].cells for o in outputs(c)
             if "text/markdown" in o.get("data", {})]
    test = next(s for s in shown if "p-value" in s)
    assert test.splitlines()[0].startswith("| agent2d | random |")
    assert "method:" in test.splitlines()[-1]


def strip_command():
    """The README's command that strips the notebooks, as arguments."""
    lines = [line for line in README.read_text().splitlines() if line.startswith("nbstripout ")]
    assert len(lines) == 1, "the README names one nbstripout command"
    return shlex.split(lines[0].split("#")[0])


@pytest.mark.parametrize("path", sorted(NOTEBOOKS.glob("*.ipynb")), ids=lambda p: p.name)
def test_committed_notebooks_carry_no_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    fix = f"run `{shlex.join(strip_command())}`"
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, f"{path.name}: {fix}"
        assert set(cell.metadata) <= {"tags"}, f"{path.name}: {fix}"
    assert set(notebook.metadata) == {"kernelspec"}, f"{path.name}: {fix}"


def test_the_strip_command_makes_a_run_notebook_clean(lab_run, tmp_path):
    _, executed = lab_run
    artefact = registry.BY_ID["study1"]
    source = nbformat.read(NOTEBOOKS / artefact.notebook, as_version=4)
    parameters = next(c for c in source.cells if "parameters" in c.metadata.get("tags", []))
    run = nbformat.from_dict(executed[artefact.id])  # outputs, counts, timings, language_info
    next(c for c in run.cells if c.id == parameters.id).source = parameters.source
    assert run != source
    saved = tmp_path / artefact.notebook
    nbformat.write(run, saved)
    command = strip_command()
    files = [str(saved) if arg.startswith("notebooks/") else arg for arg in command[1:]]
    subprocess.run([sys.executable, "-m", "nbstripout", *files], check=True, timeout=120)
    assert saved.read_bytes() == (NOTEBOOKS / artefact.notebook).read_bytes()
