"""Results: summaries, datasets, netCDF and file output, plots, failure diagnosis."""
