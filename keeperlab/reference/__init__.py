"""The real HFO server as keeperlab's ground truth.

keeperlab's simulator re-implements what decides a 1 attacker vs 1 keeper HFO trial; this
subpackage measures the system it stands for. It drives a real HFO installation (LARG/HFO with
its rcssserver and librcsc; ``HFO_HOME`` is the folder holding ``bin/HFO`` and ``hfo/``), reads
what the server records, and loads the reference data committed under ``data/reference/``:

- :mod:`~keeperlab.reference.launcher`: one block of trials, one HFO launch, with a watchdog;
- :mod:`~keeperlab.reference.agent`: the keeper process (MOVE, INTERCEPT, random, or
  keeperlab's Sarsa learner) speaking HFO's Python interface;
- :mod:`~keeperlab.reference.logs`: the server's trial log, game log (.rcg) and text log
  (.rcl) as tables;
- :mod:`~keeperlab.reference.series`: resumable series of blocks, Sarsa trainings on the server,
  and the collection of the results into ``data/reference/``;
- :mod:`~keeperlab.reference.data`: the committed reference data as DataFrames.

Running the real server needs HFO; nothing in the tests or in ``keeperlab reproduce`` does.
Reading the committed data needs nothing beyond keeperlab.
"""
