"""What reading a file written by an older attain takes: every fall-back of the readers
for files from before a table or column existed, in one place, so that the readers say
what a file holds and this module what an older file lacked.

- before the layouts (`attributes` tables): attributes by name (layout.Attributes);
- before the `columns` tables: row columns by dataset name (readers.RowColumns);
- before /enumerations: stop reasons as the codes of STOP_REASON_NAMES' order, interval
  ends as words only (`lower_end`, no `lower_end_code`);
- before the `failed` and `stop_reason` columns: the status text's prefix;
- before the `optimum` column: the best start's cost alone decides;
- before the root attribute `time_unit`: years for the budworm, seconds otherwise.
"""

import numpy as np

# The optimiser's stop reasons by attain's names, in the order of their codes in files
# without /enumerations/stop_reason (a newer file lists its own names by code).
STOP_REASON_NAMES = ("cost_change", "projected_gradient", "cost_floor", "iteration_limit",
                     "evaluation_limit", "line_search_failure", "numerical_failure")
# The ends of a profile interval, in the order of their codes in files without
# /enumerations/interval_end.
INTERVAL_ENDS = ("crossed", "bound", "failed", "steps")


def failed_from_status(status):
    """Rows that failed, by the status text (files without the `failed` column)."""
    return np.array([st.startswith("failed") for st in status], dtype=bool)


def stopped_from_status(status):
    """Rows stopped by a limit, by the status text (files without `stop_reason`)."""
    return np.array([st.startswith("stopped") for st in status], dtype=bool)


def optimum_from_best_cost(cost, failed):
    """Files without the `optimum` column: 0 for the starts within 1e-3 relative of the
    best cost, 1 for the rest (one optimum per distinct cost would be too fine)."""
    fin = cost[~failed]
    best = fin.min() if fin.size else np.nan
    return np.where(cost <= best * (1 + 1e-3) + 1e-300, 0, 1)


def time_unit(model):
    """Files without the root attribute time_unit."""
    return "yr" if model == "budworm" else "s"
