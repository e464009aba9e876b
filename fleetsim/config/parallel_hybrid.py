"""The schema of B2022's parallel-hybrid study as an experiment (``kind: parallel_hybrid_study``; issue 14, part 5).

A study file lists tractor variants (Beligoj et al. 2022, §III, §V-C, §VI): each one of the three tractors of
``data/parallel_hybrid/tractors.yaml`` with a downsized engine — ``engine_kw`` [kW], or ``downsizing`` R ∈ (0, 1]
with engine_kw = R × the tractor's rated power — a way of using the machine (``mode``), optionally the battery of
an earlier variant of the same tractor (``battery_from``: the orchard's hybrid 2 and mix reuse hybrid 1's) and an
electric-machine price replacing the book's (``motor_per_kw``: the orchard's 40 €/kW of §VI-A-3).

This module only says what a valid file looks like; what needs the tractors' data or the price book (that the
engine is not above the tractor's rated power, that the book exists and gives every price) is checked when the
batch plans the study (fleetsim.batch.kinds.parallel_hybrid), with the same kind of ConfigError.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from fleetsim.config.schema import Fraction, NonNegativeFloat, PositiveFloat, Spec
from fleetsim.exceptions import SpecFieldError

#: B2022's tractors (§III), the names of ``data/parallel_hybrid/tractors.yaml``.
TractorName = Literal["orchard", "row_crop_medium", "row_crop_heavy"]
#: The ways of using the machine (§V-C; fleetsim.powertrain.parallel_hybrid.study).
StudyMode = Literal["boost", "max_electric", "mix"]


class VariantSpec(Spec):
    """One variant of a tractor: its engine, its mode, its battery's origin and its machine price."""

    tractor: TractorName
    #: a label, unique per tractor (the table's and the files' ``variant``)
    variant: Annotated[str, Field(min_length=1)]
    #: the downsized engine's rated power [kW] …
    engine_kw: PositiveFloat | None = None
    #: … or the downsizing factor R = engine_kw / rated_kw [-] (B2022 §V-A)
    downsizing: Fraction | None = None
    mode: StudyMode = "boost"
    #: the label of an earlier variant of the same tractor whose battery this one reuses (else Fig. 8 sizes it)
    battery_from: Annotated[str, Field(min_length=1)] | None = None
    #: the electric machine's price [€/kW rated], replacing the book's ``components.electric_motor_per_kw``
    motor_per_kw: NonNegativeFloat | None = None

    @model_validator(mode="after")
    def _one_engine(self) -> VariantSpec:
        if self.engine_kw is not None and self.downsizing is not None:
            raise SpecFieldError("downsizing", f"give engine_kw ({self.engine_kw}) or downsizing "
                                 f"({self.downsizing}), not both")
        if self.engine_kw is None and self.downsizing is None:
            raise SpecFieldError("engine_kw", "give the engine: engine_kw [kW] > 0, or downsizing R in (0, 1] "
                                 "(engine_kw = R × the tractor's rated power)")
        return self

    def engine_kw_for(self, rated_kw: float) -> float:
        """The engine's rated power [kW]: ``engine_kw``, or R × ``rated_kw``."""
        if self.engine_kw is not None:
            return float(self.engine_kw)
        assert self.downsizing is not None  # (the validator wants one of the two)
        return float(self.downsizing) * rated_kw


class ParallelHybridStudySpec(Spec):
    """The schema of a ``kind: parallel_hybrid_study`` experiment file."""

    kind: Literal["parallel_hybrid_study"]
    name: Annotated[str, Field(min_length=1)]
    description: str = ""
    out: str | None = None
    #: a price book: a name of data/prices/ or a YAML file (docs/economics.md)
    prices: Annotated[str, Field(min_length=1)] = "beligoj2022_standard"
    variants: tuple[VariantSpec, ...] = Field(min_length=1)
    #: the paper-table mode: each operation's fuel and grid energy from B2022's Tables 1 and 3 and the specs from
    #: Table 4 instead of the simulation, to check the cost layer on its own (its best variants only)
    paper_table: bool = False

    @model_validator(mode="after")
    def _labels(self) -> ParallelHybridStudySpec:
        seen: dict[str, list[str]] = {}
        for i, v in enumerate(self.variants):
            earlier = seen.setdefault(v.tractor, [])
            if v.variant in earlier:
                raise SpecFieldError(f"variants[{i}].variant", f"tractor {v.tractor!r} has a variant "
                                     f"{v.variant!r} already: a label is unique per tractor")
            if v.battery_from is not None and v.battery_from not in earlier:
                later = [w.variant for w in self.variants[i:] if w.tractor == v.tractor]
                why = ("names this variant itself" if v.battery_from == v.variant else
                       "names a later variant" if v.battery_from in later else "names no variant")
                raise SpecFieldError(f"variants[{i}].battery_from", f"{why} of tractor {v.tractor!r}: battery_from "
                                     f"is the label of an earlier variant of the same tractor (earlier: {earlier})")
            earlier.append(v.variant)
        return self
