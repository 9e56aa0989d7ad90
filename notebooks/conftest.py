"""nbval runs the notebooks with the same kernel environment as ``bitlab reproduce``: one BLAS thread
and no progress bars (their timings would differ from the stored outputs)."""
import os

from bitlab.runs.execution import pinned_environment

for _name, _value in pinned_environment().items():
    os.environ.setdefault(_name, _value)
