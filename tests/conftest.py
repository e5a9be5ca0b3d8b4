"""Fixtures shared by every test module."""

import sys

import pytest


@pytest.fixture(autouse=True)
def _close_figures():
    """Close the pyplot figures a test leaves open: pyplot's figure list is per process,
    and under the README's test command (pytest-xdist) a worker runs tests of many modules
    in an order that changes from run to run, so a figure left open by one test would be
    seen by another (tests/plots/test_compare.py checks that save_all closes its own)."""
    yield
    plt = sys.modules.get("matplotlib.pyplot")
    if plt is not None:
        plt.close("all")
