"""The A/B timing helpers of workflows/bench.py (docs/scripts time their kernels with them)."""

from csph_cli.workflows import bench


def test_alternated_medians_warm_each_run_then_swap_the_order_every_round():
    calls = []
    runs = {"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}
    medians = bench.alternated_medians(runs, 4)
    assert calls == ["a", "b"] + ["b", "a", "a", "b", "b", "a", "a", "b"]
    assert list(medians) == ["a", "b"]
    assert all(m >= 0.0 for m in medians.values())
