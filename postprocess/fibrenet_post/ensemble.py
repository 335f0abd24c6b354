"""Ensembles of a sweep: several samples (random seeds) at each point, each figure as mean ± the
half-width of its 95 % confidence interval (Student's t over the samples), and the power laws
fitted to all samples with bootstrap intervals (samples drawn with replacement within each point,
the fit repeated, the 2.5 and 97.5 percentiles of the exponent: Efron & Tibshirani, An
Introduction to the Bootstrap, 1993, §13).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence, TypeVar

import numpy as np
from scipy import stats

T = TypeVar("T")
DRAWS = 200  # bootstrap resamplings of an interval


@dataclass(frozen=True)
class Interval:
    """Mean of `samples` finite values and the half-width of its 95 % confidence interval (NaN
    for fewer than two samples)."""
    mean: float
    half_width: float
    samples: int


def confidence(values: Sequence[float], level: float = 0.95) -> Interval:
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return Interval(np.nan, np.nan, 0)
    if len(v) == 1:
        return Interval(float(v[0]), np.nan, 1)
    t = stats.t.ppf(0.5 + level / 2, len(v) - 1)
    return Interval(float(np.mean(v)), float(t * np.std(v, ddof=1) / np.sqrt(len(v))), len(v))


def bootstrap(groups: Sequence[Sequence[T]], fit: Callable[[list[T]], float], draws: int = DRAWS,
              seed: int = 1, level: float = 0.95) -> tuple[float, float]:
    """Percentile interval of fit(samples) over `draws` resamplings, each group (the samples of
    one sweep point) drawn with replacement to its own size. Draws whose fit raises ValueError
    (too few distinct points left) are skipped; (NaN, NaN) when fewer than half succeed."""
    rng = np.random.default_rng(seed)
    values = []
    for _ in range(draws):
        pick = [g[k] for g in groups for k in rng.integers(0, len(g), len(g))]
        try:
            values.append(fit(pick))
        except (ValueError, RuntimeError):
            continue
    if len(values) < draws / 2:
        return np.nan, np.nan
    lo, hi = np.percentile(values, [50 * (1 - level), 50 * (1 + level)])
    return float(lo), float(hi)
