"""The benchmark of issue 17: every damper concept tuned at its best, side by side, and the verdict
on the thesis's claim (comfort without losing road holding).

- :mod:`~smoothride.benchmark.concepts`: the concepts and the parameters each is tuned on;
- :mod:`~smoothride.benchmark.roads`: the roads and speeds, the same for every concept;
- :mod:`~smoothride.benchmark.measures`: comfort, road holding, travel, energy of a run;
- :mod:`~smoothride.benchmark.tuning`: the sweep, the batch screen and the Pareto fronts;
- :mod:`~smoothride.benchmark.verdict`: the matched comparison and the verdict;
- :mod:`~smoothride.benchmark.run`: all of it for one car (:func:`run_benchmark`);
- :mod:`~smoothride.benchmark.bound`: the bound no suspension can beat (the LQ-optimal active
  quarter car on the road's spectrum), and a linear suspension's exact r.m.s. values.
"""

from smoothride.benchmark.run import (
    BenchmarkSettings,
    benchmark_car,
    full_settings,
    json_document,
    modern_car_path,
    only_roads,
    quick_settings,
    road_keys,
    run_benchmark,
)

__all__ = ["BenchmarkSettings", "benchmark_car", "full_settings", "json_document", "modern_car_path",
           "only_roads", "quick_settings", "road_keys", "run_benchmark"]
