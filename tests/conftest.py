"""Shared fixtures: a private map cache per test session, and small real maps."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from navchat.maps.hmap import HierarchicalMap


@pytest.fixture(scope="session", autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Keep built maps out of the user's cache while testing."""
    mp = pytest.MonkeyPatch()
    mp.setenv("NAVCHAT_CACHE_DIR", str(tmp_path_factory.mktemp("navchat-cache")))
    yield
    mp.undo()


@pytest.fixture(scope="session")
def liechtenstein() -> HierarchicalMap:
    """The shipped Liechtenstein extract (2015): 11 complete municipalities."""
    from navchat.maps.store import open_map

    return open_map("liechtenstein", progress=False)
