"""The model floor: validated specs and a weather season → the inputs of the physics and the DES (SPEC §1, §14).

- :mod:`fleetsim.inputs.fieldwork` — every operation of a farm matched to a vehicle (width, field power, work
  rate), the farm's implement set, the Monte Carlo draft factors;
- :mod:`fleetsim.inputs.road` — the one-way road trip to every field;
- :mod:`fleetsim.inputs.soil` — a season's soil water balance and one workability series per criterion;
- :mod:`fleetsim.inputs.checks` — pre-checks of an experiment that need the physics (implements that fit).

Everything here is a pure function of frozen specs (and of the reference tables read by :mod:`fleetsim.refdata`),
cached in-process so that a worker reuses it across scenarios. Used by the DES (:mod:`fleetsim.sim`), the
powertrains (:mod:`fleetsim.powertrain`) and batch planning.
"""
