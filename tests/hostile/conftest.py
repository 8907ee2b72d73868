"""The hostile tests' fixtures: a private cache for the models they register."""

import pytest

from tests.conftest import registry_kept


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private, empty cache folder; the models registered meanwhile are forgotten after."""
    root = tmp_path / "cache"
    (root / "models").mkdir(parents=True, mode=0o700)
    root.chmod(0o700)
    monkeypatch.setenv("QUARTERCAR_CACHE", str(root))
    with registry_kept():
        yield root
