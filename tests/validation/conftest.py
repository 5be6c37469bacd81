import pytest

from parsph import api
from parsph.io import load


@pytest.fixture
def run_case(tmp_path):
    """Run a case in-process (one rank); returns (final snapshot dict, result)."""
    def _run(case, **kw):
        res = api.run(case, tmp_path / case, **kw)
        return load(res["snapshots"][-1]), res
    return _run
