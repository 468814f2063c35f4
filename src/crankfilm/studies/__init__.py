"""Studies: sweeps (spec, store, executors, joins) and the paper's studies and report."""
