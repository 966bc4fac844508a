"""Every notebook, smoke-sized, run once as ``keeperlab reproduce`` runs it: through papermill
with the registry's smoke parameters into a temporary folder. The executed notebooks it saves
are what a person reads: each figure cell must display a PNG (an animation cell a GIF), no
cell may write to stderr, and the report's images must resolve from the executed notebook's
folder. Two of them (study1, report) are then run again as a person runs them in JupyterLab:
an ipykernel kernel started in ``notebooks/`` with ipykernel's own matplotlib backend (the
inline one: MPLBACKEND, which tox sets to Agg, is removed from its environment), the cells in
order, after editing the parameters cell to the same values; they must show the same kinds of
output, the report's images must resolve from ``notebooks/``, and the README's strip command
must make such a run notebook clean again. Then the registry's parameter checks, and the
notebooks as saved in notebooks/: no outputs."""

import gc
import json
import os
import re
import shlex
import subprocess
import sys

import nbformat
import pandas as pd
import pytest
from nbclient import NotebookClient

from keeperlab import registry

NOTEBOOKS = registry.NOTEBOOKS
README = registry.REPOSITORY / "README.md"
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")
LAB = ("study1", "report")  # run again as a person runs them; study1 reads the smoke run's data


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    written = registry.run(smoke=True, output_dir=out, jobs=2)  # as `keeperlab reproduce` does
    executed = {a.id: nbformat.read(out / "paper" / "notebooks" / a.notebook, as_version=4)
                for a in registry.ARTEFACTS}
    return out, written, executed


def with_parameters(notebook, parameters):
    """``notebook`` with its parameters cell's values replaced, as a person would edit them."""
    edited = nbformat.from_dict(notebook)
    cell = next(c for c in edited.cells if "parameters" in c.metadata.get("tags", []))
    cell.source = "\n".join(f"{name} = {value!r}" for name, value in parameters.items())
    return edited


@pytest.fixture(scope="module")
def lab_run(smoke_run):
    out, _, _ = smoke_run
    environment = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    executed = {}
    for artefact_id in LAB:
        artefact = registry.BY_ID[artefact_id]
        source = nbformat.read(NOTEBOOKS / artefact.notebook, as_version=4)
        declared = registry.notebook_parameters(artefact)
        parameters = {**artefact.smoke, "output_dir": str(out)}
        if "reference_dir" in declared:  # an installed keeperlab cannot find the checkout
            parameters["reference_dir"] = str(registry.REFERENCE)
        notebook = with_parameters(source, parameters)
        NotebookClient(notebook, kernel_name="python3", timeout=900,
                       resources={"metadata": {"path": str(NOTEBOOKS)}}).execute(env=environment)
        executed[artefact_id] = notebook
    return out, executed


def outputs(cell):
    return cell.get("outputs", [])


def every_run(smoke_run, lab_run):
    """(label, artefact, executed notebook) of both runs."""
    for artefact in registry.ARTEFACTS:
        yield "papermill", artefact, smoke_run[2][artefact.id]
    for artefact_id, notebook in lab_run[1].items():
        yield "lab", registry.BY_ID[artefact_id], notebook


def shown_markdown(notebook):
    return [o["data"]["text/markdown"] for c in notebook.cells for o in outputs(c)
            if "text/markdown" in o.get("data", {})]


def test_every_output_exists(smoke_run):
    out, written, _ = smoke_run
    for artefact in registry.ARTEFACTS:
        for path in artefact.outputs:
            assert (out / path).exists(), path
            assert (out / path).stat().st_size > 0
        assert (out / "paper" / "notebooks" / artefact.notebook).exists()
    assert len(written) == sum(len(a.outputs) for a in registry.ARTEFACTS)


def test_outputs_hold_sane_numbers(smoke_run):
    out, _, _ = smoke_run
    study = pd.read_csv(out / "data" / "study.csv")
    assert set(study.strategy) == {"agent2d", "random", "sarsa", "move", "intercept"}
    assert study.success_rate.between(0, 1).all()
    assert (study.episodes == 10).all()
    provenance = json.loads((out / "data" / "study.json").read_text())
    assert provenance["parameters"]["experiments"] == 4
    assert provenance["rows"] == len(study)
    for key in ("keeperlab", "packages", "date", "seconds", "git_commit"):
        assert key in provenance
    test = pd.read_csv(out / "paper" / "tables" / "table6-study1-test.csv")
    assert 0.0 <= test["p-value"].iloc[0] <= 1.0
    report = (out / "paper" / "README.md").read_text()
    assert "Reproduction report" in report and "verdict" in report


def test_figure_cells_display_images(smoke_run, lab_run):
    for run, artefact, notebook in every_run(smoke_run, lab_run):
        for tag, kind in (("figure", "png"), ("animation", "gif")):
            tagged = [c for c in notebook.cells if tag in c.metadata.get("tags", [])]
            if any(o.endswith(f".{kind}") for o in artefact.outputs):
                assert tagged, f"{run} {artefact.notebook} makes {kind} files but shows none"
            for cell in tagged:
                shown = sum(f"image/{kind}" in o.get("data", {}) for o in outputs(cell))
                assert shown, (f"{run} {artefact.notebook}: a {tag} cell showed no "
                               f"image/{kind}:\n{cell.source}")


def test_no_cell_writes_to_stderr_or_shows_a_bare_figure(smoke_run, lab_run):
    for run, artefact, notebook in every_run(smoke_run, lab_run):
        for cell in notebook.cells:
            for output in outputs(cell):
                assert output.get("name") != "stderr", f"{run} {artefact.notebook}: {output['text']}"
                data = output.get("data", {})
                if str(data.get("text/plain", "")).startswith("<Figure size"):
                    assert "image/png" in data, f"{run} {artefact.notebook}: a figure shown as text"


def test_report_images_resolve_from_the_notebook(smoke_run, lab_run):
    out, _, executed = smoke_run
    runs = [(executed[i], out / "paper" / "notebooks") for i in ("report", "validation")]
    runs.append((lab_run[1]["report"], NOTEBOOKS))  # notebook_dir left at its default: here
    for notebook, folder in runs:
        images = IMAGE.findall(shown_markdown(notebook)[-1])
        assert images
        for target in images:
            path = (folder / target).resolve()
            assert path.is_file() and path.is_relative_to(out), target


def test_tables_show_without_row_index(smoke_run):
    test = next(s for s in shown_markdown(smoke_run[2]["study1"]) if "p-value" in s)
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


def test_misspelt_parameter_is_an_error():
    with pytest.raises(ValueError, match="experimnets"):
        registry.check_parameters(registry.BY_ID["experiments"], {"experimnets": 3})


def test_unknown_artefact_is_an_error():
    with pytest.raises(ValueError, match="only"):
        registry.run(only=["table99"])


def test_registry_parameters_match_the_notebooks():
    for artefact in registry.ARTEFACTS:
        declared = registry.notebook_parameters(artefact)
        assert set(artefact.full) | {"output_dir"} == declared
        assert set(artefact.smoke) <= declared


def test_missing_notebooks_folder_is_an_error(monkeypatch, tmp_path):
    monkeypatch.setattr(registry, "NOTEBOOKS", tmp_path / "nowhere")
    with pytest.raises(ValueError, match="not found"):
        registry.run(only=["report"], output_dir=tmp_path)


def test_jobs_must_be_a_positive_count():
    with pytest.raises(ValueError, match="jobs"):
        registry.run(only=["report"], jobs=0)


def _code(artefact):
    """The code cells of an artefact's notebook, as saved in notebooks/."""
    notebook = nbformat.read(NOTEBOOKS / artefact.notebook, as_version=4)
    return "\n".join(c.source for c in notebook.cells if c.cell_type == "code")


def test_each_notebook_needs_the_notebooks_whose_data_it_reads():
    """A notebook that reads ``data / "x.csv"`` needs the artefact that writes it, and an
    artefact needs only ones before it (so one job runs them in registry order)."""
    writer = {o: a.id for a in registry.ARTEFACTS for o in a.outputs if o.startswith("data/")}
    position = {a.id: i for i, a in enumerate(registry.ARTEFACTS)}
    for artefact in registry.ARTEFACTS:
        source = _code(artefact)
        read = {f"data/{name}" for name in re.findall(r'data / "([^"]+)"', source)}
        wanted = {writer[f] for f in read if f in writer} - {artefact.id}
        assert wanted <= set(artefact.needs), artefact.id
        assert all(position[n] < position[artefact.id] for n in artefact.needs), artefact.id


def _schedule(jobs, fail=None, artefacts=registry.ARTEFACTS, log=None):
    """Run the scheduler on stand-in notebooks that log when they start and end."""
    import threading
    import time

    log, lock = ([] if log is None else log), threading.Lock()

    def execute(artefact):
        with lock:
            log.append(("start", artefact.id))
        time.sleep(0.02)
        if artefact.id == fail:
            raise RuntimeError(f"{fail} failed")
        with lock:
            log.append(("end", artefact.id))

    finished = [a.id for a in registry._in_order_of_needs(list(artefacts), execute, jobs)]
    return finished, log


def test_one_job_runs_the_registry_in_order():
    finished, log = _schedule(1)
    order = [a.id for a in registry.ARTEFACTS]
    assert finished == order
    assert log == [(kind, i) for i in order for kind in ("start", "end")]


def test_several_jobs_start_a_notebook_only_after_those_it_needs():
    finished, log = _schedule(3)
    assert sorted(finished) == sorted(a.id for a in registry.ARTEFACTS)
    at = {entry: k for k, entry in enumerate(log)}
    for artefact in registry.ARTEFACTS:
        for need in artefact.needs:
            assert at[("end", need)] < at[("start", artefact.id)]
    assert log[1][0] == "start"  # the second notebook started before the first ended


def test_a_failed_notebook_is_raised_and_nothing_starts_after_it():
    log = []
    with pytest.raises(RuntimeError, match="experiments failed"):
        _schedule(2, fail="experiments", log=log)
    started = [i for kind, i in log if kind == "start"]
    needing = {a.id for a in registry.ARTEFACTS if "experiments" in a.needs}
    assert "experiments" in started and not needing & set(started)
    assert len(started) < len(registry.ARTEFACTS)


def test_artefacts_that_need_each_other_are_an_error():
    from dataclasses import replace

    first, second = registry.ARTEFACTS[:2]
    loop = (replace(first, needs=(second.id,)), replace(second, needs=(first.id,)))
    with pytest.raises(RuntimeError, match="need each other"):
        _schedule(2, artefacts=loop)


# the modules whose functions run the simulator's kernels; a notebook marked
# ``kernels=False`` imports none of them (the precompile step skips a run of only such notebooks)
KERNEL_MODULES = {"simulator", "sarsa", "experiments", "validation", "ablation", "episodes",
                  "envs", "sweep", "kernels", "precompile"}


def test_a_notebook_without_kernels_imports_no_module_that_runs_them():
    import keeperlab

    def module(name):
        return getattr(getattr(keeperlab, name), "__module__", "keeperlab").split(".")[-1]

    runners = KERNEL_MODULES | {n for n in keeperlab.__all__ if module(n) in KERNEL_MODULES}
    for artefact in registry.ARTEFACTS:
        source = _code(artefact)
        imported = set(re.findall(r"from keeperlab\.(\w+)", source))
        imported |= {n.strip().split(" ")[0] for names in
                     re.findall(r"from keeperlab import ([\w, ]+)", source)
                     for n in names.split(",")}
        assert (not imported & runners) == (not artefact.kernels), artefact.id


@pytest.mark.parametrize("only, jobs, compiled", [
    (None, 2, True), (["report", "study1"], 2, False), (["figures"], 2, True),
    (None, 1, False)])
def test_several_jobs_precompile_the_kernels_first_when_a_notebook_runs_them(
        monkeypatch, only, jobs, compiled):
    import keeperlab.precompile

    calls = []
    monkeypatch.setattr(keeperlab.precompile, "precompile",
                        lambda processes, vector_env: calls.append((processes, vector_env)))
    monkeypatch.setattr(registry, "_in_order_of_needs", lambda chosen, execute, jobs: iter(()))
    registry.run(only=only, jobs=jobs)
    assert calls == ([(2, False)] if compiled else [])


# jupyter_core's run_sync keeps an event loop per thread, which nbclient never closes: the job
# threads' loops and kernel sockets are collected at the end of the test, not in a later one
@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_notebooks_run_at_once_each_start_in_the_notebooks_folder(monkeypatch, tmp_path):
    """Each kernel starts in the notebooks' folder, given to it, and the process is never moved
    there: papermill's own ``cwd`` moved it for a whole notebook, in every job's thread at once,
    so a kernel could start in the folder another notebook's end had just restored."""
    folder = tmp_path / "notebooks"
    folder.mkdir()
    probes = []
    for name in ("first", "second", "third"):
        notebook = nbformat.v4.new_notebook()
        notebook.cells = [
            nbformat.v4.new_code_cell('output_dir = "."', metadata={"tags": ["parameters"]}),
            nbformat.v4.new_code_cell(
                f"import os, pathlib\npathlib.Path(output_dir, '{name}.txt').write_text(os.getcwd())")]
        notebook.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                           "language": "python"}
        nbformat.write(notebook, folder / f"{name}.ipynb")
        probes.append(registry.Artefact(name, f"{name}.ipynb", name, full={}, smoke={},
                                        outputs=(f"{name}.txt",), kernels=False))
    monkeypatch.setattr(registry, "NOTEBOOKS", folder)
    monkeypatch.setattr(registry, "ARTEFACTS", tuple(probes))
    monkeypatch.setattr(registry, "BY_ID", {a.id: a for a in probes})
    monkeypatch.chdir(tmp_path)
    moves = []
    change = os.chdir
    monkeypatch.setattr(os, "chdir", lambda path: (moves.append(str(path)), change(path)))
    registry.run(output_dir=tmp_path / "out", jobs=2)
    assert {(tmp_path / "out" / f"{a.id}.txt").read_text() for a in probes} == {str(folder)}
    # papermill's file handler still moves to the folder it last saw for each read and write
    # (shared state across the threads too, but it starts no kernel); never to the notebooks'
    assert str(folder) not in moves
    gc.collect()
