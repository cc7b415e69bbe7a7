"""Fixtures shared by the test files."""

import os

import pytest


@pytest.fixture
def meshcat_allowed(monkeypatch):
    """A localhost Meshcat for a replay: under DRAKE_ALLOW_NETWORK=none (CI)
    allow only `meshcat`, so that package downloads stay disabled."""
    if os.environ.get("DRAKE_ALLOW_NETWORK") == "none":
        monkeypatch.setenv("DRAKE_ALLOW_NETWORK", "meshcat")
