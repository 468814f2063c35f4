"""Configuration: the case schema, loading and ``--set``, cross-field rules, rendering.

May import :mod:`crankfilm.mechanism` (pure geometry for its rules) and the leaf modules;
never the films, the dynamics or anything above.
"""
