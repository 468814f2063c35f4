"""Lubricating films: grids, the Reynolds solvers and their kernels, the journal film, the
short bearing, the piston skirt film, film loads, steady bearings and their coefficients.

Pure functions of plain values; imports only the leaf modules.
"""
