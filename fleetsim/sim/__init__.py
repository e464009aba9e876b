"""The fleet DES (docs/fleet_model.md): one scenario-year of a system on a farm through a weather season.

``scenario.run_scenario_year`` builds and runs it: the field-tasks (``tasks``), the dispatcher (``dispatch``, the
``Dispatch`` protocol), the charging policy (``charging``, ``ChargingPolicy``), the energy supply (``supplies``,
``Supply``), the tractors (``tractor``, with ``carry_over``) and the ledger (``ledger``). Each policy is found in a
registry by its spec's ``kind``.
"""
