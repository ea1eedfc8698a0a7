"""Shared small models for the frequency-domain tests (rigid slab, 6 cells: 606 coupled DOFs)."""

import pytest

from vtiss.coupled import CoupledModel
from vtiss.track import SlabTrack

SPEED = 350 / 3.6  # m/s
FRONT = 25.0  # m: wheelset 1 at 25 m, wheelset 4 at 5 m of the 30.2 m window


@pytest.fixture(scope="session")
def small_model(preset):
    return CoupledModel(preset, SlabTrack(preset.track, n_slabs=6, rigid_slab=True), SPEED)


@pytest.fixture(scope="session")
def small_frozen(small_model):
    from vtiss.frequency import frozen

    return frozen(small_model, FRONT)


@pytest.fixture(scope="session")
def small_reduced(small_frozen):
    from vtiss.frequency.reduction import reduce_track

    return reduce_track(small_frozen, max_states=200)


@pytest.fixture(scope="session")
def small_intermediate(small_frozen):
    """A 200-state second-order model of the small window for a 100 Hz band (the balanced tests)."""
    from vtiss.frequency.reduction import reduce_track

    return reduce_track(small_frozen, fmax=100.0, max_states=200)


@pytest.fixture(scope="session")
def small_balanced(small_intermediate):
    """``small_intermediate`` balanced to 180 first-order states (same 100 Hz band)."""
    from vtiss.frequency.balanced import balance

    return balance(small_intermediate, max_states=180, fmax=100.0)
