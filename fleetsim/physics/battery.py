"""Battery capacity ageing of the study authors' 2023 model (model option ``battery_ageing``, SPEC §16).

The 2023 model file multiplies the usable battery energy by a cubic in the cycles each battery has done
(``Degradation = 2`` in start_function.m; system_5122 and system_5516), with one of three coefficient sets chosen
by the charger-to-battery power ratio (start_function.m ``C_rate``). L2020 §2.7.2 says ageing was omitted from
the study, so both fleetsim profiles leave it off; it is here to measure what it would change.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence


def ageing_coefficient_set(charger_power_kw: float, rated_kwh: float, limits: Sequence[float]) -> int:
    """The coefficient set (1, 2 or 3) of a charger / battery pair (start_function.m ``C_rate``).

    P_C / E_R < 0.5 → 1; 0.5 ≤ P_C / E_R < 2 → 2; otherwise 3.

    Parameters
    ----------
    charger_power_kw : P_C [kW]
    rated_kwh : E_R [kWh]
    limits : the two ratio limits [h⁻¹], (0.5, 2.0) in the authors' model (``ageing_c_rate_limits`` of
        ``data/lagnelov2020_model.yaml``, their one place)
    """
    ratio = charger_power_kw / rated_kwh
    if ratio < limits[0]:
        return 1
    return 2 if ratio < limits[1] else 3


def capacity_factor(cycles: float, coefficients: Sequence[float]) -> float:
    """Usable capacity after ``cycles`` full cycles, as a fraction of new (system_5122) [-].

    f(c) = min(1, a c³ + b c² + d c + e) with (a, b, d, e) = ``coefficients``; set 2 gives 0.9655 new, 0.922 at
    530 cycles, 0.894 at 1000 and 0.80 at about 4200.

    Parameters
    ----------
    cycles : c, full cycles per battery [-], ≥ 0
    coefficients : (a, b, d, e) of the cubic [-]
    """
    a, b, d, e = coefficients
    c = float(cycles)
    return min(1.0, ((a * c + b) * c + d) * c + e)


def coefficients_for(table: Mapping[int, Sequence[float]], charger_power_kw: float, rated_kwh: float,
                     limits: Sequence[float]) -> tuple[float, float, float, float]:
    """The cubic's coefficients for a charger / battery pair from a table {set: (a, b, d, e)}."""
    a, b, d, e = table[ageing_coefficient_set(charger_power_kw, rated_kwh, limits)]
    return float(a), float(b), float(d), float(e)
