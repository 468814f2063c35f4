"""The paper's own words for each of its findings (Kim & Han 2004), with the section
they are in: what :mod:`crankfilm.studies.findings` judges, quoted beside the test."""

from __future__ import annotations

__all__ = ["QUOTES"]

_RES = "Results and discussion"

#: Finding key -> the paper's words, ``Section: "quote"``.
QUOTES: dict[str, str] = {
    "orbit": 'Conclusion: "the trajectories of the crankshaft using a finite bearing model '
             'are larger than that of a short bearing model"',
    "power": 'Conclusion: "power consumption of a finite bearing model is greater than '
             'that of a short bearing model"',
    "leakage": 'Conclusion: "axial oil leakage of a finite bearing model is lower than that '
               'of a short bearing model"',
    "fig3": f'{_RES}: "The trajectory of the piston top center closes to the thrust side of '
            'the cylinder wall, but the piston bottom center lies on the centerline of the '
            'cylinder."',
    "piston_clearance_orbit": f'{_RES}: "the radial trajectories of the piston are '
                              'stabilized with a decrease in clearance"',
    "piston_clearance_power": f'{_RES}: "When radial clearance of the piston becomes '
                              'enlarged, the average power consumption of the piston per '
                              'cycle decreases nonlinearly, but the average oil leakage per '
                              'cycle increases"',
    "piston_viscosity_power": f'{_RES}: "The average power consumption of the piston per '
                              'cycle increases almost linearly with the oil viscosity"',
    "piston_viscosity_leakage": f'{_RES}: "the average oil leakage per cycle varies in '
                                'inverse proportion to the lubricant viscosity"',
    "bearing_clearance": 'Conclusion: "Concerning the effect of variation on the radial '
                         'clearance of journal bearings, the trajectory of the crankshaft is '
                         'destabilized when the increase of the factor and the oil leakage '
                         'is increased, but power consumption is reduced."',
    "bearing_viscosity": 'Conclusion: "When increasing lubricant viscosity, the trajectory '
                         'of the crankshaft is stabilized but power consumption is increased '
                         'and oil leakage is decreased."',
    "gap": 'Conclusion: "As radial clearance of the journal bearings is decreased, the '
           'differences of power consumption and oil leakage between finite and short '
           'bearing model decrease as well."',
    "mass_piston": f'{_RES}: "The trajectory of the piston is stabilized with a decrease of '
                   'mass and mass moment of inertia of the piston and connecting rod"',
    "mass_shaft": f'{_RES}: "the trajectory of the crankshaft is destabilized with a '
                  'decrease of mass and mass moment of inertia of the piston and connecting '
                  'rod" and "the dynamic trajectory of the crankshaft is not largely '
                  'affected by the increase of mass and mass moment of inertia of piston '
                  'and connecting rod"',
}
