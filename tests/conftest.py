import numpy as np
import pytest

import bitlab


@pytest.fixture(scope="session")
def thesis():
    return bitlab.thesis_drillstring()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


# ---------------------------------------------------------------------- runs write only where they are told
def _tracked_changes():
    import subprocess
    from bitlab import paths
    try:
        out = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=paths.ROOT,
                             capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout if out.returncode == 0 else None


def pytest_sessionstart(session):
    session.config._bitlab_tree_before = _tracked_changes()


def pytest_sessionfinish(session, exitstatus):
    """Fail the run when tests or nbval changed a tracked file or left an unignored file in the repository."""
    before = getattr(session.config, "_bitlab_tree_before", None)
    after = _tracked_changes()
    if before is None or after is None or before == after:
        return
    new = sorted(set(after.splitlines()) - set(before.splitlines()))
    if new:
        print("\nbitlab: this test run wrote into the repository (runs must write only into build/outputs or a "
              "temporary folder):\n  " + "\n  ".join(new))
        session.exitstatus = 1
