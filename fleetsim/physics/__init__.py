"""Pure physics of the study: functions of numbers and numpy arrays, and small frozen parameter types.

One module per physical domain: ``forces`` (vehicle forces, L2020 Eq. 4–12), ``fieldwork`` (implements, field
power, width, work rate; Eq. 9–13), ``road`` (trip time and wheel energy; SPEC §6), ``energy`` (batteries, diesel,
charging; Eq. 1, 2, 14, 15), ``battery`` (ageing), ``soil_parameters``, ``soil_fluxes`` and ``soil`` (the water
balance, Eq. 3), ``workability`` (SPEC §4.4) and ``noise`` (the AR(1) series of load traces).

Nothing here reads a file or imports another part of fleetsim except :mod:`fleetsim.exceptions`: the reference
tables of ``data/`` are read by :mod:`fleetsim.refdata`, and :mod:`fleetsim.inputs` turns specs into these calls.
"""
