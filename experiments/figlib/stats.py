"""Statistics of the tables: mean and spread over runs, Student's t distribution, Welch's test,
and the bins that split a distance."""
import math

import numpy as np


def mean_std(values):
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def incomplete_beta(x, a, b):
    """The regularised incomplete beta function I_x(a, b) (continued fraction, modified Lentz)."""
    if x <= 0.0 or x >= 1.0:
        return min(max(x, 0.0), 1.0)
    if x > (a + 1.0) / (a + b + 2.0):
        return 1.0 - incomplete_beta(1.0 - x, b, a)
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) +
                     a * math.log(x) + b * math.log1p(-x)) / a
    tiny = 1e-300
    f, c, d = 1.0, 1.0, 0.0
    for i in range(400):
        m = i // 2
        if i == 0:
            numerator = 1.0
        elif i % 2 == 0:
            numerator = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m))
        else:
            numerator = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))
        d = 1.0 + numerator * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + numerator / c
        c = c if abs(c) > tiny else tiny
        f *= c * d
        if abs(1.0 - c * d) < 1e-12:
            break
    return front * (f - 1.0)


def welch_p(a, b):
    """Two-sided Welch t-test p-value of the means of a and b: Student's t with the
    Welch-Satterthwaite degrees of freedom."""
    if len(a) < 2 or len(b) < 2:
        return float("nan")
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    va = sum((x - ma) ** 2 for x in a) / (len(a) - 1) / len(a)
    vb = sum((x - mb) ** 2 for x in b) / (len(b) - 1) / len(b)
    if va + vb == 0:
        return 1.0 if ma == mb else 0.0
    t = (ma - mb) / math.sqrt(va + vb)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return incomplete_beta(df / (df + t * t), df / 2.0, 0.5)


def mean_std_cell(values):
    """'mean +- std' of values over runs, '-' when none has a value."""
    values = np.asarray(values)
    return "-" if np.isnan(values).all() else "%.2f +- %.2f" % (np.nanmean(values),
                                                                 np.nanstd(values))


def nan_mean_std(cells):
    """Mean and std over runs (axis 0) of each bin, NaN where no run has a value."""
    filled = ~np.isnan(cells).all(axis=0)
    ms, ss = np.full(cells.shape[1], np.nan), np.full(cells.shape[1], np.nan)
    ms[filled] = np.nanmean(cells[:, filled], axis=0)
    ss[filled] = np.nanstd(cells[:, filled], axis=0)
    return ms, ss


def bins(cuts):
    """[(low, high)] of the bins that `cuts` (ascending) make of [0, inf)."""
    edges = [0.0] + cuts + [np.inf]
    return list(zip(edges[:-1], edges[1:]))


def bin_names(cuts):
    """'0-0.05', ..., '> 0.3': the names of bins(cuts)."""
    return [f"{a:g}-{b:g}" if b < np.inf else f"> {a:g}" for a, b in bins(cuts)]
