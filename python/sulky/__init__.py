"""sulky: Lagrangian models of lumped mechanical systems, from a YAML file to equations,
modes, simulations, frequency responses and sweeps.

    import numpy as np
    import sulky

    m = sulky.Model.load("models/smart-sulky.yaml")
    m = m.with_parameter("k", 60.0)                  # SI: N/m
    modes = m.modes()                                # modes.freq_hz, modes.stable, print(modes)
    sim = m.simulate(t_end=10.0, output_step=0.01)   # sim.time, sim["theta"]
    H = m.frf("x1", "theta", np.linspace(1, 50, 500))

Every number is SI. Errors: ModelError (with file, line, column, help), SolverError,
AnalysisError, SignalError (all SulkyError), and ValueError for a bad argument.
"""

from ._sulky import (
    AnalysisError,
    Comparison,
    Matrices,
    Model,
    ModelError,
    Modes,
    Optimum,
    Simulation,
    SignalError,
    SolverError,
    SulkyError,
    Sweep,
    __version__,
)
from . import signal

__all__ = [
    "AnalysisError",
    "Comparison",
    "Matrices",
    "Model",
    "ModelError",
    "Modes",
    "Optimum",
    "Simulation",
    "SignalError",
    "SolverError",
    "SulkyError",
    "Sweep",
    "signal",
    "__version__",
]
