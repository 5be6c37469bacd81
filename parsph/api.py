"""Run a case from Python, as the command line does: `parsph.api.run("hydrostatic", "out",
dim=3)`. Parameters go by keyword (typed values or strings); returns the Runner summary
with the Simulation (its rows are this rank's particles at the end)."""

import dataclasses

from . import case as case_mod
from .config import RunOptions, check, from_dict
from .parallel.comm import Comm
from .runner import Runner
from .simulation import Simulation


def run(case, out, t_end=None, max_steps=0, output_every=None, checkpoint_every=0.0,
        probe_every=None, comm=None, balance_every=20, balance_threshold=1.05,
        balance_cost="particles", keep_checkpoints=3, **params):
    cls = case_mod.load(case)
    defaults = {f.name: f.default for f in dataclasses.fields(cls.Params)}
    values = dict(defaults, **params)
    if t_end is not None:
        values["t_end"] = t_end
    p = from_dict(cls.Params, values)
    opts = RunOptions(t_end=p.t_end, max_steps=max_steps,
                      output_every=cls.output_every if output_every is None else output_every,
                      checkpoint_every=checkpoint_every, keep_checkpoints=keep_checkpoints,
                      probe_every=cls.probe_every if probe_every is None else probe_every,
                      balance_every=balance_every, balance_threshold=balance_threshold,
                      balance_cost=balance_cost, progress_every=1e9)
    check(opts)
    sim = Simulation(cls(p), opts, comm or Comm(), out)
    result = Runner(sim, out).run()
    result["sim"] = sim
    return result
