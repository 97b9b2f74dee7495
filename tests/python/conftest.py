"""conftest.py — the Python module's tests speak TAP (as every test of the
suite does: scripts/test counts "ok N" lines): one line per test, the
failure's report as comments."""

import os
import sys

import pytest

_count = [0]


def pytest_collection_finish(session):
    sys.__stdout__.write(f"1..{len(session.items)}\n")
    sys.__stdout__.flush()


def pytest_runtest_logreport(report):
    if report.when == "call" or (report.when == "setup" and not report.passed):
        _count[0] += 1
        name = report.nodeid.split("::")[-1]
        if report.passed:
            line = f"ok {_count[0]} - {name}"
        elif report.skipped:
            line = f"ok {_count[0]} - {name} # SKIP {report.longrepr[-1] if isinstance(report.longrepr, tuple) else ''}"
        else:
            line = f"not ok {_count[0]} - {name}"
            for text in str(report.longrepr).splitlines()[-40:]:
                line += f"\n# {text}"
        sys.__stdout__.write(line + "\n")
        sys.__stdout__.flush()


@pytest.fixture(scope="session")
def exe():
    """The `balloon` program of the same build."""
    path = os.environ.get("BALLOON_EXE")
    if not path:
        pytest.skip("BALLOON_EXE not set")
    return path
