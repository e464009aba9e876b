"""fleetsim.batch: scenario expansion, executors, the Parquet results store with resume, summary and manifest.

Entry points: :func:`plan_batch` (validate, write nothing), :func:`run_batch` (run and store), and
:func:`run_experiment` (both). See docs/batch.md.
"""

from fleetsim.batch.runner import BatchOutcome, BatchPlan, plan_batch, run_batch, run_experiment

__all__ = ["BatchOutcome", "BatchPlan", "plan_batch", "run_batch", "run_experiment"]
