"""Labeling a whole capture archive on a Dask cluster: ``mocaplabel batch`` (docs/batch.md).

- takes.py: which takes the inputs hold, where each one's output goes, which are done already;
- label_take.py: one take labeled and written, summed up as a summary row (runs on a worker);
- summary.py: summary.csv and summary.html;
- run.py: the takes handed to a Dask cluster (a local one, or one at --scheduler), with progress.

Dask is imported only by run.py, so that the rest works without the ``batch`` extra.
"""
