import numpy as np
import pytest

import bitlab


@pytest.fixture(scope="session")
def thesis():
    return bitlab.thesis_drillstring()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
