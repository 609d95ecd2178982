import pytest

import cpgwalk


@pytest.fixture
def world():
    return cpgwalk.World("a", 0)
