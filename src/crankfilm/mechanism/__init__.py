"""The slider-crank mechanism: kinematics, cylinder pressure and the loads of the rod.

Pure functions of plain values; imports only the leaf modules.
"""
