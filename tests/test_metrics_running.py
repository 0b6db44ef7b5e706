"""Metrics accumulated chunk by chunk equal those of the whole table."""

from __future__ import annotations

import pytest

from wmr_asmc.model import config
from wmr_asmc.sim import metrics, simulate
from wmr_asmc.sim.running_metrics import TrackingAccumulator


@pytest.mark.parametrize("size", [1, 777, 10000])
def test_metrics_running_chunks_equal_whole_table(size):
    run = simulate.simulate(config.scenario("line", "asmc").with_values(
        scenario={"duration": 5.0}))
    whole = metrics.tracking_metrics(run.table)
    accumulator = TrackingAccumulator()
    for first in range(0, run.data.shape[0], size):
        accumulator.add(run.data[first:first + size], run.truth[first:first + size])
    assert accumulator.result() == whole


def test_metrics_running_without_rows_is_not_a_number():
    values = TrackingAccumulator().result()
    assert sorted(values) == sorted(metrics.REPORTED_METRICS)
    assert all(value != value for value in values.values())
