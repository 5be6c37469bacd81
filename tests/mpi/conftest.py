"""The MPI tests' guard against a test that fails on some ranks only (guard.py)."""

import guard

pytest_runtest_makereport = guard.pytest_runtest_makereport
