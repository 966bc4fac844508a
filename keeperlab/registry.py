"""Every table and figure of the paper, mapped to the notebook that makes it, its parameters
(full and smoke), its output files and the notebooks whose outputs it reads. ``run``
executes notebooks with papermill, one or several at a time, each after those it reads from,
and refuses unknown or misspelt parameters (papermill itself only warns)."""

from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from .checks import check_int


def _project_root():
    """The checkout keeperlab runs from, or the current folder when it is installed (tox
    installs a wheel and runs from the project folder)."""
    checkout = Path(__file__).resolve().parent.parent
    return checkout if (checkout / "notebooks").is_dir() else Path.cwd()


REPOSITORY = _project_root()
NOTEBOOKS = REPOSITORY / "notebooks"
REFERENCE = REPOSITORY / "data" / "reference"  # the real server's committed reference data


@dataclass(frozen=True)
class Artefact:
    id: str
    notebook: str
    description: str
    full: dict
    smoke: dict
    outputs: tuple = field(default_factory=tuple)  # relative to the output folder
    needs: tuple = ()  # ids of the artefacts whose outputs the notebook reads
    kernels: bool = True  # whether the notebook runs the simulator's compiled kernels


ARTEFACTS = (
    Artefact("experiments", "experiments.ipynb",
             "paired experiments of every strategy, training, high-power rerun (data/)",
             full={"master_seed": 2021, "experiments": 30, "episodes": 50,
                   "high_power_experiments": 1000, "workers": 2, "max_episodes": 5000,
                   "min_episodes": 200},
             smoke={"master_seed": 2021, "experiments": 4, "episodes": 10,
                    "high_power_experiments": 8, "workers": 1, "max_episodes": 40,
                    "min_episodes": 20},
             outputs=("data/study.csv", "data/study.json", "data/study_high_power.csv",
                      "data/training_curves.csv", "data/trainings.csv", "data/decisions.csv")),
    Artefact("study1", "study1.ipynb", "Study I: Tables IV-VI, Fig. 10, baselines, power",
             full={}, smoke={},
             outputs=("paper/tables/table4-base-team.md", "paper/tables/table5-random.md",
                      "paper/tables/table6-study1-test.md", "paper/tables/baselines.md",
                      "paper/figures/fig10-study1-boxplot.png"),
             needs=("experiments",), kernels=False),
    Artefact("study2", "study2.ipynb", "Study II: Tables VII-VIII, Figs 11-12, power",
             full={}, smoke={},
             outputs=("paper/tables/table7-sarsa.md", "paper/tables/table8-study2-test.md",
                      "paper/figures/fig11-training-curve.png",
                      "paper/figures/fig12-study2-boxplot.png"),
             needs=("experiments",), kernels=False),
    Artefact("figures", "figures.ipynb", "explanatory figures 2, 4, 5, 6, 7, 9",
             full={"snapshot_seed": 7}, smoke={"snapshot_seed": 7},
             outputs=tuple(f"paper/figures/{s}.png" for s in (
                 "fig2-trial-snapshot", "fig4-tile-coding", "fig5-state-variables",
                 "fig6-normalisation", "fig7-paper-tiles", "fig9-goalie-flowchart")),
             needs=("experiments",)),  # the flowchart's path counts: data/decisions.csv
    Artefact("episodes", "episodes.ipynb", "animated GIFs of a goal and a save",
             full={"first_seed": 0}, smoke={"first_seed": 0},
             outputs=("paper/figures/episode-goal.gif", "paper/figures/episode-save.gif")),
    Artefact("validation", "validation.ipynb",
             "the simulator against the real HFO server: paper/validation.md",
             full={"trials": 1500, "master_seed": 2026, "recorded_trials": 0,
                   "reference_dir": "", "notebook_dir": ""},
             smoke={"trials": 30, "master_seed": 2026, "recorded_trials": 250,
                    "reference_dir": "", "notebook_dir": ""},
             outputs=("data/validation/outcomes.csv", "paper/validation.md",
                      "paper/figures/validation-rates.png",
                      "paper/figures/validation-lengths.png",
                      "paper/figures/validation-residuals.png")),
    Artefact("ablation", "ablation.ipynb",
             "which reading of the Sarsa keeper reaches the paper's 37 %: paper/ablation.md",
             full={"store": "data/sweeps/ablation", "master_seed": 2021, "experiments": 30,
                   "episodes": 50, "max_episodes": 5000, "min_episodes": 200, "workers": 2,
                   "reference_dir": ""},
             smoke={"store": "data/sweeps/ablation-smoke", "master_seed": 2021,
                    "experiments": 3, "episodes": 5, "max_episodes": 40, "min_episodes": 20,
                    "workers": 1, "reference_dir": ""},
             outputs=("data/ablation.csv", "data/ablation.json", "paper/ablation.md")
             + tuple(f"paper/figures/ablation-{f}.png" for f in (
                 "decision-interval", "lambda", "epsilon", "gamma", "alpha", "traces",
                 "representation", "reward", "scoring"))),
    Artefact("report", "report.ipynb", "the reproduction report paper/README.md",
             full={"reference_dir": "", "notebook_dir": ""},
             smoke={"reference_dir": "", "notebook_dir": ""},
             outputs=("paper/README.md",), needs=("experiments",), kernels=False),
)
BY_ID = {a.id: a for a in ARTEFACTS}


def notebook_parameters(artefact):
    """Parameter names the notebook declares (its ``parameters`` cell)."""
    import papermill

    return set(papermill.inspect_notebook(str(NOTEBOOKS / artefact.notebook)))


def check_parameters(artefact, parameters):
    declared = notebook_parameters(artefact)
    unknown = sorted(set(parameters) - declared)
    if unknown:
        raise ValueError(f"notebook {artefact.notebook} has no parameter(s) {unknown}; it "
                         f"takes {sorted(declared)}")


def run(only=None, smoke=False, output_dir=REPOSITORY, overrides=None, progress=False, jobs=1):
    """Execute the notebooks (all, or the ids in ``only``) into ``output_dir``; executed
    notebooks go to ``output_dir/paper/notebooks``. ``jobs`` notebooks run at once, each
    once the chosen notebooks it reads from (``Artefact.needs``) have finished, in registry
    order otherwise; with 1, one after the other in registry order. The outputs do not depend
    on ``jobs``; with more than one, the kernels the notebooks run are first compiled into
    the cache on two processes (:func:`keeperlab.precompile.precompile`), so that the
    notebooks load them rather than each compiling the same kernels at once. ``progress``
    shows a bar over the notebooks. Returns the output files written, in registry order. If a
    notebook fails, the ones running finish, no other starts, and the first failure is
    raised."""
    import papermill

    ids = list(only) if only else [a.id for a in ARTEFACTS]
    unknown = [i for i in ids if i not in BY_ID]
    if unknown:
        raise ValueError(f"only must name artefacts from {list(BY_ID)}, got {unknown}")
    jobs = check_int("jobs", jobs, 1)
    missing = [a.notebook for a in ARTEFACTS if a.id in ids and not (NOTEBOOKS / a.notebook).exists()]
    if missing:
        raise ValueError(f"notebooks {missing} not found in {NOTEBOOKS}: run keeperlab reproduce "
                         "from the keeperlab checkout")
    output_dir = Path(output_dir).resolve()
    chosen = [a for a in ARTEFACTS if a.id in ids]
    calls = {}
    for artefact in chosen:
        parameters = dict(artefact.smoke if smoke else artefact.full)
        parameters.update((overrides or {}).get(artefact.id, {}))
        parameters["output_dir"] = str(output_dir)
        executed = output_dir / "paper" / "notebooks" / artefact.notebook
        declared = notebook_parameters(artefact)
        if "reference_dir" in declared and not parameters.get("reference_dir"):
            # absolute: the kernel runs in notebooks/, and an installed keeperlab cannot tell
            # where the checkout is from there
            parameters["reference_dir"] = str(REFERENCE)
        if "notebook_dir" in declared and not parameters.get("notebook_dir"):
            # where the executed notebook is read, for the links in what it displays
            parameters["notebook_dir"] = str(executed.parent)
        check_parameters(artefact, parameters)
        calls[artefact.id] = (executed, parameters)

    def execute(artefact):
        executed, parameters = calls[artefact.id]
        executed.parent.mkdir(parents=True, exist_ok=True)
        # the kernel starts in notebooks/ (nbclient's resources path): papermill's own ``cwd``
        # changes this process's folder for the whole run, which with several jobs at once
        # could start a kernel in the folder another notebook's end restored
        papermill.execute_notebook(str(NOTEBOOKS / artefact.notebook), str(executed),
                                   parameters=parameters, progress_bar=False,
                                   kernel_name="python3",
                                   resources={"metadata": {"path": str(NOTEBOOKS)}})
        missing = [o for o in artefact.outputs if not (output_dir / o).exists()]
        if missing:
            raise RuntimeError(f"notebook {artefact.notebook} did not write {missing}")

    if jobs > 1 and any(a.kernels for a in chosen):
        from .precompile import precompile

        precompile(2, vector_env=False)  # no notebook steps the vector env
    with tqdm(total=len(chosen), disable=not progress, unit="notebook", desc="reproduce") as bar:
        for _ in _in_order_of_needs(chosen, execute, jobs):
            bar.update()
    return [output_dir / o for a in chosen for o in a.outputs]


def _in_order_of_needs(chosen, execute, jobs):
    """Call ``execute`` on each artefact of ``chosen``, ``jobs`` at a time, each after the
    artefacts of ``chosen`` it needs; yields each finished artefact."""
    ids = {a.id for a in chosen}
    waiting, done, failure = list(chosen), set(), None
    with ThreadPoolExecutor(jobs) as pool:
        running = {}
        while waiting or running:
            ready = [a for a in waiting if set(a.needs) & ids <= done]
            while failure is None and ready and len(running) < jobs:
                artefact = ready.pop(0)
                waiting.remove(artefact)
                running[pool.submit(execute, artefact)] = artefact
            if not running:
                if failure is None:
                    raise RuntimeError(f"artefacts {[a.id for a in waiting]} need each other")
                break
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in finished:
                artefact = running.pop(future)
                if future.exception() is not None:
                    failure = failure or future.exception()
                    continue
                done.add(artefact.id)
                yield artefact
    if failure is not None:
        raise failure
