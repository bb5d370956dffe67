"""Shared pytest set-up: headless matplotlib (Agg) for every test."""
import os

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
