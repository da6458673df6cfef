"""Converged reference values of the paper's plate, shared by the tests.

Legendre-Ritz at 60 x 60 terms (inverse pencil), computed once through the API; the
scikit-fem Argyris Richardson extrapolation agrees within 1.5e-6 (see docs/convergence.md).
First six natural frequencies [Hz] and the static tip deflection w(l, b/2) [m] under
q = q0 x / l, q0 = 1 Pa.
"""

FREQUENCIES_HZ = (
    232.90047235,
    1455.87606936,
    1586.60235262,
    4089.43434207,
    4947.57383906,
    8044.87617735,
)
TIP_DEFLECTION_M = 8.8447252724e-07
