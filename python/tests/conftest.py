"""Shared fixtures of the binding's tests: a cell on a committed flatten8 state and its frame."""

import pytest

import clothbench as cb


@pytest.fixture(scope="session")
def exp1_spec():
    return cb.cell_spec(snapshot=cb.flatten8_state("exp1"), framing="follow_cloth",
                        table_size=(4.0, 4.0))


@pytest.fixture(scope="session")
def exp1_frame(exp1_spec):
    return cb.make_cell(exp1_spec).capture()
