"""fleetsim: discrete-event simulation of autonomous electric and hybrid tractor fleets.

The public Python API (:mod:`fleetsim.api`): ``fleetsim.load_experiment(path)``, ``fleetsim.run(experiment, …)``,
``fleetsim.Results`` (``Results.open(folder)``), and the report's figure functions in :mod:`fleetsim.report`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from fleetsim._version import __version__

if TYPE_CHECKING:  # pragma: no cover
    from fleetsim.api import Experiment, Results, load_experiment, run

__all__ = ["Experiment", "Results", "__version__", "load_experiment", "run"]

#: The names of fleetsim.api re-exported here.
_API = frozenset(__all__) - {"__version__"}


def __getattr__(name: str) -> Any:
    # The API is imported when first used (PEP 562), not with the package: `fleetsim --help` and every batch
    # worker import fleetsim's sub-packages without paying for pandas, pyarrow and matplotlib.
    if name in _API:
        from fleetsim import api

        return getattr(api, name)
    raise AttributeError(f"module 'fleetsim' has no attribute {name!r}")
