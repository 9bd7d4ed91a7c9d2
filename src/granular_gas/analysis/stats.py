"""Small statistics: the log of a sample variance, weighted least squares, a
chi-squared quantile, and when to inflate an error by sqrt(chi2/dof).  The
special functions and the quantile are scipy's (imported where used: scipy.special
is slow to load, and the workflow imports this module at every start)."""

from __future__ import annotations

import math

import numpy as np

Z95 = 1.959963984540054


def log_variance_bias(dof):
    """E[ln s^2] - ln sigma^2 for a normal sample variance with ``dof`` degrees of freedom."""
    from scipy import special

    return float(special.digamma(0.5 * dof)) - math.log(0.5 * dof)


def log_variance_var(dof):
    """var[ln s^2] for a normal sample variance with ``dof`` degrees of freedom."""
    from scipy import special

    return float(special.polygamma(1, 0.5 * dof))


# -- weighted least squares ----------------------------------------------------


def wls(X, y, se):
    """Weighted least squares with known errors; a dict.

    ``beta``, ``cov`` (from the errors alone, not rescaled), ``chi2``, ``dof``,
    ``chi2_per_dof`` (nan without dof), ``residuals`` (y - X beta) and
    ``pulls`` (residuals / se).
    """
    X = np.asarray(X, float)
    y = np.asarray(y, float)
    se = np.asarray(se, float)
    w = 1.0 / se**2
    A = X.T @ (w[:, None] * X)
    cov = np.linalg.pinv(A)
    beta = cov @ (X.T @ (w * y))
    resid = y - X @ beta
    chi2 = float(np.sum(w * resid**2))
    dof = int(X.shape[0] - np.linalg.matrix_rank(A))
    return {"beta": beta, "cov": cov, "chi2": chi2, "dof": dof,
            "chi2_per_dof": chi2 / dof if dof > 0 else math.nan, "residuals": resid, "pulls": resid / se}


def chi2_quantile95(dof):
    """The 95 % point of chi^2 with ``dof`` degrees of freedom."""
    from scipy import special

    return float(special.chdtri(dof, 0.05))  # the inverse of chi^2's survival function


def scaled_se(se, chi2_per_dof, dof):
    """se inflated by sqrt(chi2/dof) only where the fit is rejected at the 5 % level.

    With calibrated errors a chi^2 within its 95 % range is noise and
    inflating by it (Birge ratio) over-reports, most at small dof (by ~20 %
    for dof = 1, measured); a rejected fit means the model is wrong at this
    precision, and the scatter is then the honest error.
    """
    if dof > 0 and np.isfinite(chi2_per_dof) and chi2_per_dof * dof > chi2_quantile95(dof):
        return se * math.sqrt(chi2_per_dof)
    return se
