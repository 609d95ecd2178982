"""The statistics the studies' reports and comparisons rest on, from scipy.stats, and
Holm's adjustment, which scipy.stats does not have under that name (a few lines).

p-values from scipy agree with the hand-written versions these replaced (a continued
fraction for Student's t, a hypergeometric sum for Fisher, a binomial sum for the sign
test) to within 5e-15 on the PSL study's p-values, far below the three decimals the
reports print: `cpgwalk compare` prints the long run's and Table I's comparisons as
before, character for character; `cpgwalk report` rewrites the PSL study's report.md byte
for byte, and its report.json differs in the last digits of its p-values. `fisher_exact` keeps the two-sided rule "tables no more
likely than the observed one", which is scipy's."""
from __future__ import annotations

import math
import warnings

import numpy as np

# scipy is imported by each function, so that the console parser (which declares the
# commands built on these) does not load it.


def t_sf_two_sided(t: float, df: float) -> float:
    """P(|T| >= |t|) for Student's t with df degrees of freedom."""
    from scipy import stats as _st
    return float(2.0 * _st.t.sf(abs(t), df))


def t_quantile_975(df: float) -> float:
    """The 97.5 % quantile of Student's t (the half-width factor of a 95 % interval)."""
    from scipy import stats as _st
    return float(_st.t.ppf(0.975, df))


def mean_ci(values: list[float]) -> tuple[float, float]:
    """Mean and the half-width of its 95 % interval (Student t over seeds); one value has
    no interval (nan)."""
    v = np.asarray(values, float)
    if v.size < 2:
        return float(v.mean()), float("nan")
    return float(v.mean()), t_quantile_975(v.size - 1) * float(v.std(ddof=1)) / math.sqrt(v.size)


def welch(a: list[float], b: list[float]) -> tuple[float, float]:
    """Welch's t statistic and two-sided p-value for mean(a) != mean(b); nan, nan when both
    samples are constant (no spread: the test is undefined)."""
    from scipy import stats as _st
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.var(ddof=1) / a.size + b.var(ddof=1) / b.size == 0.0:
        return float("nan"), float("nan")
    with warnings.catch_warnings():
        # scipy warns of precision loss on nearly constant samples (a cell whose episodes
        # all but one reach the cap); the p it returns there is the one to print.
        warnings.simplefilter("ignore", RuntimeWarning)
        r = _st.ttest_ind(a, b, equal_var=False)
    return float(r.statistic), float(r.pvalue)


def holm(p_values: list[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values (same order): a family of m tests, the k-th smallest
    p multiplied by m - k + 1, made monotone, capped at 1. Rejecting where the adjusted p
    is below alpha keeps the family-wise error rate at alpha, under any dependence between
    the tests (the studies' are dependent: the same runs at several step counts)."""
    order = sorted(range(len(p_values)), key=lambda i: p_values[i])
    adjusted, running = [1.0] * len(p_values), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p_values) - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted


def fisher_exact(a: int, b: int, c: int, d: int) -> float:
    """Two-sided p of Fisher's exact test on the table [[a, b], [c, d]]."""
    from scipy import stats as _st
    return float(_st.fisher_exact([[a, b], [c, d]], alternative="two-sided").pvalue)


def sign_test(wins: int, losses: int) -> float:
    """Two-sided p of the sign test (binomial(wins + losses, 1/2)); nan without a
    non-tied pair."""
    from scipy import stats as _st
    if wins + losses == 0:
        return float("nan")
    return float(_st.binomtest(max(wins, losses), wins + losses, 0.5).pvalue)
