"""Statistics of the tables: mean and sample standard deviation over runs, Student's t
distribution, Welch's and the paired t-test with confidence intervals and the smallest
detectable difference, and the bins that split a distance."""
import collections
import math

import numpy as np


def mean_std(values):
    """Mean and sample standard deviation (ddof 1; NaN for a single value) of values."""
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, math.nan
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))


def mean_std_text(values, digits=2):
    """'mean +- sample std' of values with `digits` decimals, the mean alone for one value, '-'
    for none."""
    if not values:
        return "-"
    m, s = mean_std(values)
    return f"{m:.{digits}f}" if math.isnan(s) else f"{m:.{digits}f} +- {s:.{digits}f}"


def nan_mean_std(cells):
    """Mean and sample std over runs (axis 0) of each column, leaving out NaN (a run without a
    value there): NaN where no run has a value, std NaN where one has."""
    ms, ss = np.full(cells.shape[1], np.nan), np.full(cells.shape[1], np.nan)
    for column, values in enumerate(cells.T):
        values = [v for v in values if not np.isnan(v)]
        if values:
            ms[column], ss[column] = mean_std(values)
    return ms, ss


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


def t_cdf(t, df):
    """P(T <= t) of Student's t distribution with df degrees of freedom."""
    tail = 0.5 * incomplete_beta(df / (df + t * t), df / 2.0, 0.5)
    return 1.0 - tail if t > 0 else tail


def t_quantile(p, df):
    """The t with t_cdf(t, df) = p, by bisection."""
    low, high = -1.0, 1.0
    while t_cdf(low, df) > p:
        low *= 2.0
    while t_cdf(high, df) < p:
        high *= 2.0
    for _ in range(100):
        middle = (low + high) / 2.0
        low, high = (middle, high) if t_cdf(middle, df) < p else (low, middle)
    return (low + high) / 2.0


# the tests' two-sided level, and the power at which the smallest detectable difference is given
ALPHA = 0.05
POWER = 0.8

# a t-test of a difference of means: the difference, its standard error, the degrees of freedom,
# the two-sided p, the ends of its 1 - ALPHA confidence interval, and the smallest true
# difference it detects with probability POWER at level ALPHA
TTest = collections.namedtuple("TTest", "diff se df p low high detectable")


def t_test(diff, se, df):
    """The TTest of a difference with standard error se and df degrees of freedom. With se 0 (to
    rounding: every pair differs by the same amount, or neither side varies) there is no test:
    p is NaN and the interval one point. The smallest detectable difference is
    (t_{1-ALPHA/2} + t_{POWER}) se, the normal approximation of the noncentral t."""
    half, reach = t_quantile(1.0 - ALPHA / 2.0, df), t_quantile(POWER, df)
    if se <= 1e-12 * max(1.0, abs(diff)):
        p = math.nan
    else:
        t = diff / se
        p = incomplete_beta(df / (df + t * t), df / 2.0, 0.5)
    return TTest(diff, se, df, p, diff - half * se, diff + half * se, (half + reach) * se)


def welch(a, b):
    """Welch's t-test of mean(a) - mean(b): the sample variances, Student's t with the
    Welch-Satterthwaite degrees of freedom; None with fewer than 2 values on a side."""
    if len(a) < 2 or len(b) < 2:
        return None
    (ma, sa), (mb, sb) = mean_std(a), mean_std(b)
    va, vb = sa * sa / len(a), sb * sb / len(b)
    if va + vb == 0:
        return t_test(ma - mb, 0.0, len(a) + len(b) - 2)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return t_test(ma - mb, math.sqrt(va + vb), df)


def welch_p(a, b):
    """Two-sided p of Welch's t-test of the means of a and b, NaN with fewer than 2 values on a
    side."""
    test = welch(a, b)
    return math.nan if test is None else test.p


def paired(a, b):
    """Student's t-test of the mean of the differences a_i - b_i of pairs (n - 1 degrees of
    freedom); None with fewer than 2 pairs."""
    diffs = [x - y for x, y in zip(a, b)]
    if len(diffs) < 2:
        return None
    m, s = mean_std(diffs)
    return t_test(m, s / math.sqrt(len(diffs)), len(diffs) - 1)


def mean_std_cell(values):
    """mean_std_text of the values over runs that are not NaN."""
    return mean_std_text([v for v in values if not np.isnan(v)])


def bins(cuts):
    """[(low, high)] of the bins that `cuts` (ascending) make of [0, inf)."""
    edges = [0.0] + cuts + [np.inf]
    return list(zip(edges[:-1], edges[1:]))


def bin_names(cuts):
    """'0-0.05', ..., '> 0.3': the names of bins(cuts)."""
    return [f"{a:g}-{b:g}" if b < np.inf else f"> {a:g}" for a, b in bins(cuts)]
