"""The statistics of an "A is at least as good as B" claim, as
tools/compare_techniques judges it (the standard library only):

- per run (scene x camera preset), the paired differences A - B of one
  measure over the draws (noise seeds x start offsets);
- a one-sided lower confidence bound of their mean from Student's t
  distribution, against a margin fixed beforehand: the claim holds on a
  measure when the bound lies above the margin (H0: mean <= margin);
- a run holds when every measure does (an intersection-union test: the run's
  p-value is the largest of its measures');
- Holm's step-down correction of the runs' p-values across the runs, so that
  the chance of calling any inferior run non-inferior stays at alpha.
"""
import math
import statistics

# The margins, fixed before any run: A's mean may fall this far below B's.
MARGINS = {"recall": -0.01, "precision": -0.02}
ALPHA = 0.05


def _beta_continued_fraction(a, b, x):
    """The continued fraction of the regularized incomplete beta function
    (modified Lentz's method)."""
    tiny, eps = 1e-300, 1e-15
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 1000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < eps:
            break
    return h


def incomplete_beta(a, b, x):
    """I_x(a, b), the regularized incomplete beta function, 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                     + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _beta_continued_fraction(a, b, x) / a
    return 1.0 - front * _beta_continued_fraction(b, a, 1.0 - x) / b


def t_cdf(t, df):
    """P(T <= t) for Student's t with `df` degrees of freedom."""
    tail = 0.5 * incomplete_beta(df / 2.0, 0.5, df / (df + t * t))
    return 1.0 - tail if t > 0 else tail


def t_quantile(p, df):
    """The t with P(T <= t) = p (bisection on t_cdf), 0 < p < 1."""
    if not 0.0 < p < 1.0:
        raise ValueError(f"t_quantile: p = {p} is not in (0, 1)")
    lo, hi = -1.0, 1.0
    while t_cdf(lo, df) > p:
        lo *= 2.0
    while t_cdf(hi, df) < p:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12:
            break
    return 0.5 * (lo + hi)


def one_sided(differences, margin, alpha=ALPHA):
    """The paired differences' mean, its one-sided (1 - alpha) lower and upper
    bounds and the p-value of H0: mean <= margin."""
    n = len(differences)
    if n < 2:
        raise ValueError(f"one_sided: {n} differences; a bound needs at least 2")
    mean = statistics.mean(differences)
    se = statistics.stdev(differences) / math.sqrt(n)
    if se == 0.0:
        return {"mean": mean, "lower": mean, "upper": mean, "p": 0.0 if mean > margin else 1.0}
    q = t_quantile(1.0 - alpha, n - 1)
    return {"mean": mean, "lower": mean - q * se, "upper": mean + q * se,
            "p": 1.0 - t_cdf((mean - margin) / se, n - 1)}


def holm(p_values):
    """Holm's adjusted p-values, in the order given: the k-th smallest p times
    (m - k + 1), made monotone, at most 1. A hypothesis is rejected at alpha when
    its adjusted p-value is <= alpha."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted


def judge(runs, margins, alpha=ALPHA):
    """Verdicts of one claim over its runs. `runs`: {run: {measure: [A - B per
    draw]}}; `margins`: {measure: margin}. Returns {run: {measure: {mean,
    lower, upper, p, margin}, "p": the run's, "p_holm", "verdict"}}: "holds"
    when Holm's adjusted p <= alpha; "fails" when some measure's upper bound
    lies below its margin (A is worse than the margin allows); else "not shown".
    """
    result = {}
    for run, measures in runs.items():
        entry = {}
        for measure, margin in margins.items():
            entry[measure] = dict(one_sided(measures[measure], margin, alpha), margin=margin)
        entry["p"] = max(entry[m]["p"] for m in margins)
        result[run] = entry
    keys = list(result)
    for run, adjusted in zip(keys, holm([result[k]["p"] for k in keys])):
        entry = result[run]
        entry["p_holm"] = adjusted
        if adjusted <= alpha:
            entry["verdict"] = "holds"
        elif any(entry[m]["upper"] < margins[m] for m in margins):
            entry["verdict"] = "fails"
        else:
            entry["verdict"] = "not shown"
    return result
