# Shared fixtures of the Python tests: ctest passes DEPRIT_CLI (the just-built deprit) and
# DEPRIT_SOURCE_DIR, and PYTHONPATH=build/python.
import os
import pathlib

import pytest

import deprit

SOURCE = pathlib.Path(os.environ.get("DEPRIT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("DEPRIT_CLI")
    if not path:
        pytest.skip("DEPRIT_CLI (the deprit executable) is not set")
    return path


@pytest.fixture(scope="session")
def attitude4():
    return deprit.generate(deprit.models.attitude(), 4, progress=False)


@pytest.fixture(scope="session")
def duffing4():
    return deprit.generate(deprit.models.duffing(), 4, progress=False)
