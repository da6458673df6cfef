"""Independent reference models used to verify the main solver.

Nothing in this subpackage is on the main computational path of dragonwing;
the models here exist only to check the assumed-modes (Rayleigh-Ritz) solution
by an independent method. :mod:`dragonwing.verification.fem` is a
finite-element model of the cantilever Kirchhoff plate built on scikit-fem
(optional ``fem`` extra).
"""
