"""Time integration on the films: the implicit step, periodic orbits (shooting and
Floquet multipliers), the piston, the crankshaft, single-bearing orbits.

Imports :mod:`crankfilm.film`, :mod:`crankfilm.mechanism` and the leaf modules; never the
case (:mod:`crankfilm.config`).
"""
