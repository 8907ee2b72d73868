"""Derivation of the quarter-car models: free bodies -> SymPy -> CasADi -> C.

Submodules: :mod:`derive.freebody` (bodies, elements, d'Alembert),
:mod:`derive.parameters` (the parameter catalogue), :mod:`derive.spec` (a
model as data), :mod:`derive.models` (the models), :mod:`derive.switches`
(a piecewise model's hybrid form), :mod:`derive.to_casadi` (SymPy to CasADi) and
:mod:`derive.codegen` (writes ``generated/``). Run ``python -m derive DIR``.
"""
