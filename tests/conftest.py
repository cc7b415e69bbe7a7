"""Fixtures shared by the test files."""

import os

import pytest


def pytest_addoption(parser):
    parser.addoption(
        "--diff-ik", choices=("drake", "closed_form"), default=None,
        help="run the full-trial tests with controller.diff_ik set to this "
             "(issue 11's A/B of the slow set); default: each experiment's own")


def pytest_configure(config):
    kind = config.getoption("--diff-ik")
    if kind is not None:
        from tests import trial_helpers
        trial_helpers.DIFF_IK = kind


@pytest.fixture
def meshcat_allowed(monkeypatch):
    """A localhost Meshcat for a replay: under DRAKE_ALLOW_NETWORK=none (CI)
    allow only `meshcat`, so that package downloads stay disabled."""
    if os.environ.get("DRAKE_ALLOW_NETWORK") == "none":
        monkeypatch.setenv("DRAKE_ALLOW_NETWORK", "meshcat")
