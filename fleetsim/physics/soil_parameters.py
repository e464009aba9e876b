"""Constants of one soil and their consistency (SPEC §4.3 table; L2020 §2.4).

Soil constants are percent by weight; a percentage becomes millimetres of water in the layer as
``mm = % × depth_mm / 100 × bulk density [g/cm³]`` (× 3.3 for the 300-mm clay loam of density 1.1).
The bundled table ``data/soils.csv`` is read by :mod:`fleetsim.refdata.soils`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fleetsim.physics.constants import SOIL_DEPTH_MM

#: Columns of the soil table, in order; ``depth_mm`` may be omitted (then :data:`DEFAULT_DEPTH_MM`).
SOIL_COLUMNS: tuple[str, ...] = (
    "name",
    "bulk_density_g_cm3",
    "field_capacity_pct",
    "saturation_pct",
    "wilting_point_pct",
    "plastic_limit_pct",
    "k_fc_mm_per_d",
    "k_sat_mm_per_d",
    "depth_mm",
)

#: Depth of the uniform top layer the balance describes [mm] (SPEC §4.3;
#: :data:`~fleetsim.physics.constants.SOIL_DEPTH_MM`).
DEFAULT_DEPTH_MM = SOIL_DEPTH_MM


@dataclass(frozen=True)
class SoilParameters:
    """Constants of one soil (SPEC §4.3 table; percentages by weight).

    Attributes
    ----------
    name : the soil's name in ``data/soils.csv`` (``clay_loam``, ``loam``, ``sandy_loam``).
    bulk_density_g_cm3 : dry bulk density [g/cm³].
    field_capacity_pct : field capacity FC [% by weight].
    saturation_pct : saturation SAT [% by weight].
    wilting_point_pct : permanent wilting point PWP [% by weight].
    plastic_limit_pct : plastic limit [% by weight].
    k_fc_mm_per_d : drainage rate at field capacity K_FC [mm/d].
    k_sat_mm_per_d : drainage rate at saturation K_SAT [mm/d].
    depth_mm : depth of the uniform top layer [mm].
    """

    name: str
    bulk_density_g_cm3: float
    field_capacity_pct: float
    saturation_pct: float
    wilting_point_pct: float
    plastic_limit_pct: float
    k_fc_mm_per_d: float
    k_sat_mm_per_d: float
    depth_mm: float = DEFAULT_DEPTH_MM

    def __post_init__(self) -> None:
        problem = soil_problem({f: getattr(self, f) for f in SOIL_COLUMNS[1:]})
        if problem is not None:
            field, value, what = problem
            raise ValueError(f"soil {self.name!r}: {field} = {value!r}: {what}")

    def pct_to_mm(self, pct: float) -> float:
        """Water in the layer [mm] for a content in percent by weight: % × depth/100 × density."""
        return pct * self.depth_mm / 100.0 * self.bulk_density_g_cm3

    @property
    def field_capacity_mm(self) -> float:
        """FC [mm] (89.76 for clay loam)."""
        return self.pct_to_mm(self.field_capacity_pct)

    @property
    def saturation_mm(self) -> float:
        """SAT [mm] (151.8 for clay loam)."""
        return self.pct_to_mm(self.saturation_pct)

    @property
    def wilting_point_mm(self) -> float:
        """PWP [mm] (56.1 for clay loam)."""
        return self.pct_to_mm(self.wilting_point_pct)

    @property
    def plastic_limit_mm(self) -> float:
        """Plastic limit [mm] (93.39 for clay loam)."""
        return self.pct_to_mm(self.plastic_limit_pct)

    @property
    def drainage_exponent(self) -> float:
        """b = ln(K_SAT / K_FC) / ln(SAT / FC) [-] (SPEC §4.3; 7.14 for clay loam).

        With this b the drainage law passes through both K_FC at FC and K_SAT at SAT.
        """
        return math.log(self.k_sat_mm_per_d / self.k_fc_mm_per_d) / math.log(
            self.saturation_pct / self.field_capacity_pct
        )


def soil_problem(values: dict[str, float]) -> tuple[str, float, str] | None:
    """The first inconsistent constant of a soil as (field, value, what is allowed), or None.

    Every constant must be a positive finite number, PWP < FC < SAT and K_FC < K_SAT.
    """
    for field in SOIL_COLUMNS[1:]:
        value = values[field]
        if isinstance(value, bool) or not (
            isinstance(value, (int, float)) and math.isfinite(value) and value > 0
        ):
            return field, value, "must be a positive finite number"
    pwp, fc, sat = values["wilting_point_pct"], values["field_capacity_pct"], values["saturation_pct"]
    if not pwp < fc < sat:
        return "field_capacity_pct", fc, f"must lie between wilting_point_pct ({pwp}) and saturation_pct ({sat})"
    if not values["k_fc_mm_per_d"] < values["k_sat_mm_per_d"]:
        return (
            "k_sat_mm_per_d",
            values["k_sat_mm_per_d"],
            f"must exceed k_fc_mm_per_d ({values['k_fc_mm_per_d']})",
        )
    return None


def normalise_soil_name(name: str) -> str:
    """A soil name in the table's spelling: lower case, underscores (``"Clay-Loam"`` → ``clay_loam``)."""
    return str(name).strip().lower().replace("-", "_").replace(" ", "_")
