"""Numbers of theory that the studies compare with, each with its source.

Kept in one place so that a figure, a table and the README quote the same value.
"""

# Haff's law T = T0 exp(-2 gamma tau) with 2 gamma = k (1 - alpha^2) in d = 1
# (Haff, J. Fluid Mech. 134, 401 (1983); the paper's eq. for 2 gamma).
# Under molecular chaos -d ln T/d tau = (1 - alpha^2) <|g|^3> / (4 T <|g|>),
# g = v_i - v_j of two independent velocities: for a Gaussian distribution
# <|g|^3>/<|g|> = 4T, so k = 1; for the paper's uniform start on [-v, v]
# (T = v^2/3, g triangular on [-2v, 2v]) <|g|^3>/<|g|> = (4/5 v^3)/(2/3 v) =
# 6/5 v^2 = 3.6 T, so k = 0.9 at tau = 0.
K_GAUSSIAN = 1.0
K_UNIFORM = 0.9


def k_theory(init):
    """Initial kinetic-theory k for a start ``'uniform'`` or ``'gaussian'``."""
    return {"uniform": K_UNIFORM, "gaussian": K_GAUSSIAN}[init]


# Kurtosis <c^4>/<c^2>^2 of the reference distributions: uniform 9/5, Gaussian 3.
KURTOSIS_UNIFORM = 1.8
KURTOSIS_GAUSSIAN = 3.0

# Late-time cooling of the 1D inelastic gas in the sticky-gas (ballistic
# aggregation) universality class: T ~ t^(-2/3) (Ben-Naim, Chen, Doolen &
# Redner, PRL 83, 4069 (1999)).
BETA_STICKY = 2.0 / 3.0
