"""pytest configuration of the command-line tests: every test needs the built binary."""

import os

import pytest

from cli_support import vtolkit_bin


@pytest.fixture(scope="session", autouse=True)
def vtolkit() -> str:
    path = vtolkit_bin()
    if not os.path.exists(path):
        pytest.fail(f"the vtolkit binary {path} does not exist (build it, or set VTOLKIT_BIN)")
    return path
