"""Shared fixtures (the verification builders live in golf_env.dynamics.verification)."""

import pytest

from golf_env.dynamics import ClubModel


@pytest.fixture(scope="session")
def default_model():
    from golf_env.club.catalog import get_club

    return ClubModel.build(get_club())
