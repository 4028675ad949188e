"""Shared paths for the Python API tests (CTest sets these; defaults fit a build/ tree)."""
import os
import subprocess
import sys

import pytest

ROOT = os.environ.get("HUAUV_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BUILD = os.path.join(ROOT, "build")
# build/'s module for a bare `pytest tests/python`, after the PYTHONPATH entries: CTest sets
# PYTHONPATH to its own build's, which must win (inserted first, build/ had every other build,
# the ASan one, test build/'s module).
_env = {os.path.realpath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p}
sys.path.insert(max((i + 1 for i, p in enumerate(sys.path) if os.path.realpath(p or ".") in _env), default=0),
                os.path.join(BUILD, "python"))


def config(name):
    return os.path.join(ROOT, "configs", name)


@pytest.fixture
def huauv_bin():
    return os.environ.get("HUAUV_BIN", os.path.join(BUILD, "apps", "huauv"))


@pytest.fixture
def trace_bin():
    return os.environ.get("HUAUV_TRACE_BIN", os.path.join(BUILD, "tests", "python", "nav_env_trace"))


@pytest.fixture
def tmp(tmp_path):
    return tmp_path


def run(*cmd):
    r = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return r
