import os

import pytest

import cpgwalk

# Ray clusters started by the tests stay on the loopback address: without this Ray gives
# its nodes the machine's outward address. No usage reports either. (Set before any test
# imports Ray; the processes Ray starts inherit them.)
os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")


@pytest.fixture
def world():
    return cpgwalk.World("a", 0)


@pytest.fixture(scope="session")
def ray_module():
    """Ray, for the tests that need it. They fail, not skip, when Ray is missing: the test
    set-up installs it (the [test] extra). CPGWALK_NO_RAY=1 switches them off explicitly."""
    if os.environ.get("CPGWALK_NO_RAY") == "1":
        pytest.skip("CPGWALK_NO_RAY=1: the Ray tests are switched off")
    try:
        import ray
    except ImportError as e:
        pytest.fail(f"Ray is not installed ({e}); pip install 'cpgwalk[ray]', or set CPGWALK_NO_RAY=1 "
                    "to skip the Ray tests on purpose")
    return ray
