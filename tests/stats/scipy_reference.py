#!/usr/bin/python3
"""Reference values for tests/stats, computed by SciPy (run with Debian's /usr/bin/python3).

Reads one JSON object from stdin whose keys name batches of cases; prints one JSON object with the
same keys, each holding a list of results in the order of the cases. Everything here is SciPy's
own code path (ttest_ind, mannwhitneyu, trim_mean, bootstrap, t/norm) or a plain NumPy/Python
implementation written from the published definitions (Holm, the stratified bootstrap of rliable,
Colas et al.'s power formula), never a port of the C++ under test.
"""
import json
import math
import sys

try:
    import numpy as np
    import scipy
    from scipy import integrate, optimize, special, stats
except ImportError as e:  # exit status 77 tells the C++ runner to skip, not fail
    print(f"cannot import SciPy/NumPy: {e}", end="")
    sys.exit(77)


def finite_or_none(v):
    v = float(v)
    if math.isnan(v):
        return None
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return v


def t_upper_quantile(tail, df):
    """q with P(T > q) = tail. scipy's t.ppf (cdflib) is only good to about 1e-9 relative at small
    non-integer df, so its answer is polished by root finding on t.sf (cephes, near machine precision)."""
    guess = stats.t.isf(tail, df)
    return optimize.brentq(lambda q: stats.t.sf(q, df) - tail, 0.5 * guess, 2.0 * guess, xtol=1e-300, rtol=4 * np.finfo(float).eps)


def welch(case):
    x, y = np.asarray(case["x"], float), np.asarray(case["y"], float)
    alt, conf = case["alternative"], case["confidence"]
    res = stats.ttest_ind(x, y, equal_var=False, alternative=alt)
    # scipy 1.10's ttest_ind reports no df or interval; both from their textbook definitions.
    vx, vy = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    df = (vx + vy) ** 2 / (vx ** 2 / (len(x) - 1) + vy ** 2 / (len(y) - 1))
    se = math.sqrt(vx + vy)
    diff = x.mean() - y.mean()
    if alt == "two-sided":
        q = t_upper_quantile((1 - conf) / 2, df)
        lo, hi = diff - q * se, diff + q * se
    elif alt == "greater":
        lo, hi = diff - t_upper_quantile(1 - conf, df) * se, math.inf
    else:
        lo, hi = -math.inf, diff + t_upper_quantile(1 - conf, df) * se
    # Cohen's d with the pooled standard deviation.
    pooled = math.sqrt(((len(x) - 1) * x.var(ddof=1) + (len(y) - 1) * y.var(ddof=1)) / (len(x) + len(y) - 2))
    return {"t": float(res.statistic), "p": float(res.pvalue), "df": df, "ci_low": finite_or_none(lo),
            "ci_high": finite_or_none(hi), "cohens_d": diff / pooled}


def tost(case):
    """Two one-sided Welch tests, each one SciPy's ttest_ind on x shifted by a bound of the region:
    mean(x - c) - mean(y) = d - c with the same variances, so its t is (d - c) / se."""
    x, y = np.asarray(case["x"], float), np.asarray(case["y"], float)
    low, high = case["low"], case["high"]

    def p(shift, alternative):
        return float(stats.ttest_ind(x - shift, y, equal_var=False, alternative=alternative).pvalue)

    above_low, below_high = p(low, "greater"), p(high, "less")
    conf = case["confidence"]
    vx, vy = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    df = (vx + vy) ** 2 / (vx ** 2 / (len(x) - 1) + vy ** 2 / (len(y) - 1))
    q = t_upper_quantile((1 - conf) / 2, df)
    diff, se = x.mean() - y.mean(), math.sqrt(vx + vy)
    return {"p_above_low": above_low, "p_below_high": below_high, "p": max(above_low, below_high),
            "p_below_low": p(low, "less"), "p_above_high": p(high, "greater"),
            "ci_low": diff - q * se, "ci_high": diff + q * se}


def mwu(case):
    res = stats.mannwhitneyu(case["x"], case["y"], use_continuity=case.get("continuity", True),
                             alternative=case["alternative"], method=case["method"])
    return {"u": float(res.statistic), "p": finite_or_none(res.pvalue)}


def poi_pairs(x, y):
    """P(X > Y) + 0.5 P(X = Y) by counting all pairs (independent of ranks)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    return float((x[:, None] > y[None, :]).mean() + 0.5 * (x[:, None] == y[None, :]).mean())


STATISTICS = {
    "mean": lambda a, axis=-1: np.mean(a, axis=axis),
    "median": lambda a, axis=-1: np.median(a, axis=axis),
    "iqm": lambda a, axis=-1: stats.trim_mean(a, 0.25, axis=axis),
}


def bootstrap(case):
    x = np.asarray(case["x"], float)
    stat = STATISTICS[case["statistic"]]
    res = stats.bootstrap((x,), stat, vectorized=True, n_resamples=case["n_resamples"],
                          confidence_level=case["confidence"], method=case["method"],
                          random_state=np.random.default_rng(case["seed"]))
    dist = np.sort(res.bootstrap_distribution)
    estimate = float(stat(x))
    p0 = ((dist < estimate).sum() + (dist <= estimate).sum()) / (2.0 * len(dist))
    # Jackknife acceleration written from Efron's definition (deterministic, no resampling).
    jack = np.array([stat(np.delete(x, i)) for i in range(len(x))])
    u = (len(x) - 1) * (jack.mean() - jack)
    den = (u ** 2).sum()
    accel = float((u ** 3).sum() / (6.0 * den ** 1.5)) if den > 0 else 0.0
    return {"low": finite_or_none(res.confidence_interval.low),
            "high": finite_or_none(res.confidence_interval.high),
            "estimate": estimate, "p0": float(p0), "acceleration": accel,
            "quantiles": [float(np.percentile(dist, 100.0 * q)) for q in case["levels"]]}


def stratified(case):
    """rliable's stratified bootstrap: resample the runs of each task independently."""
    rng = np.random.default_rng(case["seed"])
    b = case["n_resamples"]
    tasks = [np.asarray(t, float) for t in case["tasks"]]
    resampled = [t[rng.integers(0, len(t), size=(b, len(t)))] for t in tasks]
    if case["aggregate"] == "iqm":
        estimate = stats.trim_mean(np.concatenate(tasks), 0.25, axis=None)
        dist = stats.trim_mean(np.concatenate(resampled, axis=1), 0.25, axis=1)
    else:
        estimate = np.mean([t.mean() for t in tasks])
        dist = np.mean(np.stack([r.mean(axis=1) for r in resampled]), axis=0)
    return {"estimate": float(estimate),
            "quantiles": [float(np.percentile(dist, 100.0 * q)) for q in case["levels"]]}


def poi(case):
    rng = np.random.default_rng(case["seed"])
    b = case["n_resamples"]
    xs = [np.asarray(t, float) for t in case["x_tasks"]]
    ys = [np.asarray(t, float) for t in case["y_tasks"]]
    per_task_u = [stats.mannwhitneyu(x, y, alternative="greater").statistic / (len(x) * len(y))
                  for x, y in zip(xs, ys)]
    dist = np.zeros(b)
    for x, y in zip(xs, ys):
        rx = x[rng.integers(0, len(x), size=(b, len(x)))]
        ry = y[rng.integers(0, len(y), size=(b, len(y)))]
        dist += ((rx[:, :, None] > ry[:, None, :]).mean(axis=(1, 2))
                 + 0.5 * (rx[:, :, None] == ry[:, None, :]).mean(axis=(1, 2)))
    dist /= len(xs)
    return {"estimate_mwu": float(np.mean(per_task_u)),
            "estimate_pairs": float(np.mean([poi_pairs(x, y) for x, y in zip(xs, ys)])),
            "quantiles": [float(np.percentile(dist, 100.0 * q)) for q in case["levels"]]}


def holm(p):
    """Holm's step-down procedure, plain Python."""
    m = len(p)
    order = sorted(range(m), key=lambda i: p[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
    return adjusted


def power(case):
    """Colas et al. 2018 (generalised to n1 != n2 through the Welch–Satterthwaite df)."""
    s1, s2, n1, n2 = case["s1"], case["s2"], case["n1"], case["n2"]
    v1, v2 = s1 * s1 / n1, s2 * s2 / n2
    nu = (v1 + v2) ** 2 / (v1 ** 2 / (n1 - 1) + v2 ** 2 / (n2 - 1))
    t_eps = case["effect"] / math.sqrt(v1 + v2)
    beta = stats.t.cdf(t_upper_quantile(case["alpha"], nu) - t_eps, nu)
    return {"power": float(1 - beta), "nu": nu}


def margin_power(case):
    """Power of non-inferiority and TOST under Satterthwaite's model of the standard error
    (se^2 ~ sigma_d^2 chi2_nu / nu, independent of d ~ N(delta, sigma_d^2)), written from that model.
    Each one-sided rejection probability is SciPy's noncentral t (nct.sf at t_{1-alpha,nu}; SciPy 1.10
    wraps Boost's nct, so it is also integrated here: E_S[Phi(lambda - t_c S)]); the TOST joint
    probability E_S[Phi(a - t_c S) - Phi(b + t_c S)]+ is integrated with QUADPACK (integrate.quad)
    over the density of S = chi_nu / sqrt(nu), written from its definition."""
    s1, s2, n1, n2 = case["s1"], case["s2"], case["n1"], case["n2"]
    delta, margin, alpha = case["delta"], case["margin"], case["alpha"]
    v1, v2 = s1 * s1 / n1, s2 * s2 / n2
    nu = (v1 + v2) ** 2 / (v1 ** 2 / (n1 - 1) + v2 ** 2 / (n2 - 1))
    sd = math.sqrt(v1 + v2)
    tc = t_upper_quantile(alpha, nu)
    with np.errstate(all="ignore"):
        p_low = float(stats.nct.sf(tc, nu, (delta + margin) / sd))    # rejects d <= -margin
        p_high = float(stats.nct.sf(tc, nu, (margin - delta) / sd))   # rejects d >= +margin
    a, b = (margin - delta) / sd, (-margin - delta) / sd
    log_norm = math.log(2.0) * (1.0 - nu / 2.0) - math.lgamma(nu / 2.0) + 0.5 * math.log(nu)

    def density(s):  # sqrt(nu) chi_pdf(s sqrt(nu); nu), chi_pdf(x; k) = x^(k-1) e^(-x^2/2) / (2^(k/2-1) Gamma(k/2))
        x = s * math.sqrt(nu)
        return math.exp(log_norm + (nu - 1.0) * math.log(x) - 0.5 * x * x) if x > 0 else (math.exp(log_norm) if nu == 1 else 0.0)

    def integrate_over_s(f, upper):
        upper = min(upper, 50.0)  # beyond s = 50 the density is below 1e-500
        if upper <= 0:
            return 0.0
        pts = [p for p in (1.0, 1.0 - 3.0 / math.sqrt(nu), 1.0 + 3.0 / math.sqrt(nu)) if 0 < p < upper]
        return float(integrate.quad(lambda s: f(s) * density(s), 0.0, upper, points=pts or None,
                                    epsabs=1e-13, epsrel=1e-11, limit=500)[0])

    ndtr = special.ndtr
    tost = integrate_over_s(lambda s: max(ndtr(a - tc * s) - ndtr(b + tc * s), 0.0), (a - b) / (2 * tc))
    noninf = integrate_over_s(lambda s: ndtr((delta + margin) / sd - tc * s), 50.0)
    return {"noninferiority": p_low, "noninferiority_integral": noninf, "upper_one_sided": p_high, "tost": tost,
            "nu": nu}


def descriptive(case):
    x = np.asarray(case["x"], float)
    return {"mean": float(x.mean()), "median": float(np.median(x)), "iqm": float(stats.trim_mean(x, 0.25)),
            "trim_0.1": float(stats.trim_mean(x, 0.1)), "std": float(x.std(ddof=1)) if len(x) > 1 else None,
            "quantiles": [float(np.percentile(x, 100.0 * q)) for q in case.get("levels", [])]}


HANDLERS = {"welch": welch, "tost": tost, "mwu": mwu, "bootstrap": bootstrap, "stratified": stratified, "poi": poi,
            "holm": holm, "power": power, "margin_power": margin_power, "descriptive": descriptive}


def main():
    request = json.load(sys.stdin)
    answer = {}
    for key, cases in request.items():
        if key not in HANDLERS:
            sys.exit(f"scipy_reference.py: unknown batch '{key}' (known: {', '.join(HANDLERS)})")
        answer[key] = [HANDLERS[key](c) for c in cases]
    answer["scipy_version"] = scipy.__version__
    json.dump(answer, sys.stdout)


if __name__ == "__main__":
    main()
