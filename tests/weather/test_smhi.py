"""The SMHI open-data reader and importer (SPEC §4.1) on small fixtures in the real file layout."""

from __future__ import annotations

import calendar
import hashlib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fleetsim.exceptions import WeatherDataError
from fleetsim.weather.dataset import WeatherDataset, thornthwaite_heat_index
from fleetsim.weather.smhi import import_smhi, read_smhi_csv

FIXTURES = Path(__file__).parent / "fixtures"
PRECIP = FIXTURES / "smhi-opendata_7_97510_precipitation.csv"
PRECIP_DAILY = FIXTURES / "smhi-opendata_5_97530_precipitation_daily.csv"
TEMP = FIXTURES / "smhi-opendata_22_97510_temperature.csv"
SUN = FIXTURES / "smhi-opendata_10_98735_sunshine.csv"
SUN_TABLE = FIXTURES / "table_sunshine.csv"

#: Monthly means of the parameter-22 fixture [°C].
TEMP_2018 = [-2.5, -6.0, -3.0, 5.0, 13.9, 15.6, 20.2, 18.0, 13.1, 7.4, 3.3, -0.2]
TEMP_2019 = [-3.2, 0.9, 1.6, 6.3, 9.3, 16.4, 16.6, 16.7, 11.3, 5.8, 2.1, 1.2]

_BLOCKS = {
    7: ("Nederbördsmängd;summa 1 timme, 1 gång/tim;millimeter", "Datum;Tid (UTC);Nederbördsmängd;Kvalitet;;Tidsutsnitt:"),
    10: ("Solskenstid;summa 1 timme, 1 gång/tim;second", "Datum;Tid (UTC);Solskenstid;Kvalitet;;Tidsutsnitt:"),
    2: (
        "Lufttemperatur;medelvärde 1 dygn, 1 gång/dygn, kl 00;celsius",
        "Från Datum Tid (UTC);Till Datum Tid (UTC);Representativt dygn;Lufttemperatur;Kvalitet;;Tidsutsnitt:",
    ),
}


def write_smhi(path: Path, parameter: int, rows: list[str]) -> Path:
    """Write an SMHI open-data CSV in the corrected-archive layout (metadata blocks, data header, rows)."""
    param_line, data_header = _BLOCKS[parameter]
    text = "\n".join(
        [
            "Stationsnamn;Stationsnummer;Stationsnät;Mäthöjd (meter över marken)",
            "Test Station;99999;SMHIs stationsnät;2.0",
            "",
            "Parameternamn;Beskrivning;Enhet",
            param_line,
            "",
            "Tidsperiod (fr.o.m);Tidsperiod (t.o.m);Höjd (meter över havet);Latitud (decimalgrader);Longitud (decimalgrader)",
            "2000-01-01 00:00:00;2024-06-01 06:00:00;10.0;59.0;17.0",
            "",
            data_header,
            *rows,
        ]
    )
    path.write_text(text + "\n", encoding="utf-8")
    return path


def edited(tmp_path: Path, source: Path, line: int, new: str | None, name: str | None = None) -> Path:
    """A copy of ``source`` with 1-based ``line`` replaced by ``new`` (deleted when None)."""
    lines = source.read_text(encoding="utf-8").splitlines()
    if new is None:
        del lines[line - 1]
    else:
        lines[line - 1] = new
    out = tmp_path / (name or source.name)
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return out


def import_fixture(precipitation: list[Path] | None = None, **kw: object) -> WeatherDataset:
    kw.setdefault("n_hours", 8)
    kw.setdefault("sunshine_table", SUN_TABLE)
    return import_smhi(precipitation or [PRECIP], [TEMP], [], **kw)  # type: ignore[arg-type]


# ------------------------------------------------------------------------------------------------ reading
def test_hourly_precipitation_file_parses_exactly() -> None:
    s = read_smhi_csv(PRECIP)
    assert s.parameter == 7
    assert s.metadata["station"]["Stationsnamn"] == "Uppsala Aut"
    assert s.metadata["station"]["Stationsnummer"] == "97510"
    assert s.metadata["parameter"]["Enhet"] == "millimeter"
    assert s.metadata["periods"][0]["Latitud (decimalgrader)"] == "59.8471"
    d = s.data
    assert len(d) == 21  # data rows are lines 11…31
    assert d["time_utc"].iloc[0] == pd.Timestamp("2018-03-15 22:00", tz="UTC")
    assert d["line"].tolist() == list(range(11, 32))
    row = d.iloc[4]  # line 15: 2018-03-16;02:00:00;1.5;Y
    assert (row["time_utc"], row["value"], row["quality"], row["line"]) == (pd.Timestamp("2018-03-16 02:00", tz="UTC"), 1.5, "Y", 15)
    assert d["value"].sum() == pytest.approx(0.4 + 0.2 + 1.5 + 0.3 + 0.1 + 2.0 + 0.6 + 0.8)  # float sum of the column
    assert s.quality_counts() == {"G": 19, "Y": 1, "R": 1}


def test_monthly_temperature_file_parses_exactly() -> None:
    s = read_smhi_csv(TEMP)
    assert s.parameter == 22
    d = s.data
    assert len(d) == 24
    assert d["representative"].iloc[0] == "2018-01"
    assert d["from_utc"].iloc[0] == pd.Timestamp("2018-01-01 00:00:01", tz="UTC")
    assert d["to_utc"].iloc[-1] == pd.Timestamp("2020-01-01 00:00:00", tz="UTC")
    assert d["value"].tolist() == TEMP_2018 + TEMP_2019
    assert s.quality_counts() == {"G": 23, "Y": 1, "R": 0}


def test_daily_precipitation_and_sunshine_files_parse_exactly() -> None:
    daily = read_smhi_csv(PRECIP_DAILY)
    assert daily.parameter == 5
    assert daily.data["representative"].tolist() == ["2018-03-14", "2018-03-15", "2018-03-16"]
    assert daily.data["value"].tolist() == [0.0, 4.8, 2.4]
    sun = read_smhi_csv(SUN)
    assert sun.parameter == 10
    assert sun.data["value"].tolist() == [0.0, 1260.0, 3600.0, 3600.0]
    assert sun.metadata["station"]["Stationsnamn"] == "Stockholm Sol"


def test_parameter_falls_back_to_the_file_name_without_a_parameter_block(tmp_path: Path) -> None:
    lines = PRECIP.read_text(encoding="utf-8").splitlines()
    del lines[3:6]  # the Parameternamn block and its blank line
    path = tmp_path / PRECIP.name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    s = read_smhi_csv(path)
    assert s.parameter == 7
    assert len(s.data) == 21


@pytest.mark.parametrize(
    ("line", "new", "where", "value", "problem"),
    [
        (1, "Stationsnamn,Stationsnummer,Stationsnät", "line 1", "Stationsnamn,Stationsnummer,Stationsnät", "wrong separator ','"),
        (1, "Station;Nummer;Nät;Höjd", "line 1", "Station;Nummer;Nät;Höjd", "bad header"),
        (10, "Datum;Tid;Nederbördsmängd;Kvalitet;;Tidsutsnitt:", "line 10", "Datum;Tid;Nederbördsmängd;Kvalitet", "bad header"),
        (5, "Lufttemperatur;momentanvärde, 1 gång/tim;celsius", "line 5, column 'Parameternamn'", "Lufttemperatur;momentanvärde, 1 gång/tim", "unknown or unsupported SMHI parameter"),
        (5, "Nederbördsmängd;summa 1 timme, 1 gång/tim;inch", "line 5, column 'Enhet'", "inch", "unit"),
        (15, "2018-03-16;02:00:00;1,5;Y;;Kvalitetskoderna:", "line 15, column 'Nederbördsmängd'", "1,5", "not a number"),
        (14, "2018-03-16;01:00:00;-0.2;G;;Samplingstid = 1 timme", "line 14, column 'Nederbördsmängd'", "-0.2", "negative"),
        (14, "2018-03-16;01:00:00;130.0;G;;", "line 14, column 'Nederbördsmängd'", "130.0", "out of range"),
        (13, "2018-03-16;00:00:00;0.2;X;;", "line 13, column 'Kvalitet'", "X", "unknown quality code"),
        (13, "2018-03-16;00:30:00;0.2;G;;", "line 13, column 'Tid (UTC)'", "00:30:00", "full hour"),
        (13, "2018-03-32;00:00:00;0.2;G;;", "line 13, column 'Datum;Tid (UTC)'", "2018-03-32 00:00:00", "not a date"),
        (13, "2018-03-15;23:00:00;0.2;G;;", "line 13, column 'Datum'", "2018-03-15 23:00:00+00:00", "not after the row on line 12"),
        (13, "2018-03-16;00:00:00", "line 13", "2018-03-16;00:00:00", "expected at least 4"),
    ],
)
def test_malformed_files_name_file_line_and_value(tmp_path: Path, line: int, new: str, where: str, value: str, problem: str) -> None:
    path = edited(tmp_path, PRECIP, line, new)
    with pytest.raises(WeatherDataError) as info:
        read_smhi_csv(path)
    err = info.value
    assert err.file == str(path)
    assert err.location == where
    assert str(err.value).startswith(value)
    assert problem in err.problem
    assert str(path) in str(err) and where in str(err)


def test_file_without_data_header_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "no_data.csv"
    path.write_text("\n".join(PRECIP.read_text(encoding="utf-8").splitlines()[:8]) + "\n", encoding="utf-8")
    with pytest.raises(WeatherDataError, match="no data header"):
        read_smhi_csv(path)


def test_non_utf8_file_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "latin1.csv"
    path.write_bytes(PRECIP.read_text(encoding="utf-8").encode("latin-1"))
    with pytest.raises(WeatherDataError, match="not UTF-8") as info:
        read_smhi_csv(path)
    assert info.value.location == "line 1"  # 'ä' of 'Stationsnät' is the first non-UTF-8 byte


# ------------------------------------------------------------------------------------------------ import
def test_hourly_precipitation_is_sliced_from_local_season_start() -> None:
    ds = import_fixture()
    assert ds.labels == ["2018", "2019"]
    s2018 = ds.season("2018")
    assert s2018.year == 2018 and s2018.season_start == "03-16" and s2018.n_hours == 8
    # Hour 0 = 16 March 00:00 CET = 15 March 23:00 UTC; the sum stamped t covers [t - 1 h, t), so hour 0 is the
    # row stamped 2018-03-16 00:00 (0.2 mm, line 13) and hour 7 the row stamped 07:00 (0.1 mm). The rows stamped
    # 2018-03-15 23:00 (0.4 mm) and 2018-03-16 08:00 (2.0 mm) fall outside the 8-hour season.
    assert s2018.precipitation_mm.tolist() == [0.2, 0.0, 1.5, 0.0, 0.0, 0.3, 0.0, 0.1]
    assert ds.season("2019").precipitation_mm.tolist() == [0.0, 0.6, 0.0, 0.0, 0.0, 0.0, 0.8, 0.0]


def test_summer_season_start_uses_daylight_saving_time(tmp_path: Path) -> None:
    # 1 June 00:00 CEST = 31 May 22:00 UTC, so hour 0 is the row stamped 23:00 UTC of 31 May.
    rows = [f"2018-05-31;{h:02d}:00:00;{v};G;;" for h, v in ((21, "9.0"), (22, "8.0"), (23, "0.5"))]
    rows += [f"2018-06-01;{h:02d}:00:00;{v};G;;" for h, v in ((0, "0.7"), (1, "0.0"), (2, "3.0"))]
    path = write_smhi(tmp_path / "p.csv", 7, rows)
    ds = import_smhi([path], [TEMP], [], sunshine_table=SUN_TABLE, season_start="06-01", n_hours=3)
    assert ds.season("2018").precipitation_mm.tolist() == [0.5, 0.7, 0.0]


def test_a_missing_hour_is_an_error_naming_file_line_and_hour(tmp_path: Path) -> None:
    path = edited(tmp_path, PRECIP, 16, None)  # drop 2018-03-16;03:00:00 (season hour 3)
    with pytest.raises(WeatherDataError) as info:
        import_fixture([path])
    err = info.value
    assert err.file == str(path)
    assert err.location == "line 15"  # the last row before the gap
    assert err.value == "hour 2018-03-16 02:00–03:00 UTC"
    assert "gap: 1 hour(s)" in err.problem and "season 2018" in err.problem and "season hour 3" in err.problem


def test_an_empty_value_is_a_gap_on_its_own_line(tmp_path: Path) -> None:
    path = edited(tmp_path, PRECIP, 17, "2018-03-16;04:00:00;;G;;")
    with pytest.raises(WeatherDataError) as info:
        import_fixture([path])
    assert info.value.location == "line 17"
    assert info.value.value == "hour 2018-03-16 03:00–04:00 UTC"


def test_fill_zero_fills_and_counts_missing_hours(tmp_path: Path) -> None:
    path = edited(tmp_path, PRECIP, 16, None)
    ds = import_fixture([path], fill="zero")
    assert ds.season("2018").precipitation_mm.tolist() == [0.2, 0.0, 1.5, 0.0, 0.0, 0.3, 0.0, 0.1]  # hour 3 was 0.0 anyway
    assert ds.metadata["filled_hours"] == {"method": "zero", "per_season": {"2018": 1}}


def test_dropping_quality_codes_turns_their_rows_into_gaps(tmp_path: Path) -> None:
    with pytest.raises(WeatherDataError, match="gap: 2 hour"):
        import_fixture(drop_quality=("Y", "R"))
    # the codes are dropped from every file: November 2018 (Y, line 21) leaves the heat index a month short
    with pytest.raises(WeatherDataError, match="heat index") as info:
        import_fixture(drop_quality=("Y", "R"), fill="zero")
    assert info.value.value == "2018: months [11]"
    temp = edited(tmp_path, TEMP, 21, "2018-11-01 00:00:01;2018-12-01 00:00:00;2018-11;3.3;G;;")
    ds = import_smhi([PRECIP], [temp], [], sunshine_table=SUN_TABLE, n_hours=8, drop_quality=("Y", "R"), fill="zero")
    # the Y row (1.5 mm, hour 2) and the R row (0.3 mm, hour 5) are gone
    assert ds.season("2018").precipitation_mm.tolist() == [0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1]
    assert ds.metadata["dropped_quality"] == ["R", "Y"]


def test_daily_precipitation_needs_the_explicit_flag_and_is_spread_over_24_hours() -> None:
    with pytest.raises(WeatherDataError, match="spread_daily"):
        import_fixture([PRECIP_DAILY])
    ds = import_fixture([PRECIP_DAILY], spread_daily=True)
    assert ds.labels == ["2018"]
    # 4.8 mm over 15 March 06:00 – 16 March 06:00 UTC = 0.2 mm/h for season hours 0…6 (15 March 23:00 – 16 March
    # 06:00 UTC); then 2.4 mm / 24 h = 0.1 mm/h from 16 March 06:00 UTC (hour 7).
    np.testing.assert_allclose(ds.season("2018").precipitation_mm, [0.2] * 7 + [0.1], rtol=0, atol=1e-15)  # x/24 rounding
    assert ds.metadata["daily_precipitation_spread"] is True


def test_overlapping_precipitation_files_are_rejected(tmp_path: Path) -> None:
    rows = ["2018-03-16;05:00:00;0.0;G;;", "2018-03-16;06:00:00;0.0;G;;"]
    other = write_smhi(tmp_path / "other.csv", 7, rows)
    with pytest.raises(WeatherDataError, match="must not overlap") as info:
        import_fixture([PRECIP, other])
    assert info.value.location in ("line 11", "line 18")
    assert "hour 2018-03-16 04:00–05:00 UTC" == info.value.value


def test_records_shorter_than_a_season_are_rejected() -> None:
    with pytest.raises(WeatherDataError, match="do not cover one whole season"):
        # the daily file spans 14 March 06:00 – 17 March 06:00 UTC: 72 hours, not 100
        import_fixture([PRECIP_DAILY], spread_daily=True, n_hours=100)


def test_monthly_temperature_gives_the_twelve_months_and_heat_index() -> None:
    ds = import_fixture()
    s = ds.season("2018")
    assert s.air_temperature_c.tolist() == TEMP_2018
    # I = Σ (T/5)^1.514 over T > 0: (5.0/5)^1.514 = 1 for April, plus May…November; Jan–Mar and Dec are ≤ 0.
    months = [5.0, 13.9, 15.6, 20.2, 18.0, 13.1, 7.4, 3.3]
    assert s.heat_index == pytest.approx(sum((t / 5) ** 1.514 for t in months), rel=1e-12)
    assert s.heat_index == pytest.approx(33.178, abs=5e-4)  # the same sum, written out to 3 decimals


def test_missing_temperature_month_names_the_year_and_month(tmp_path: Path) -> None:
    path = edited(tmp_path, TEMP, 34, None)  # line 34 is 2019-12
    with pytest.raises(WeatherDataError) as info:
        import_smhi([PRECIP], [path], [], sunshine_table=SUN_TABLE, n_hours=8)
    assert info.value.value == "2019: months [12]"
    assert "heat index" in info.value.problem


def _daily_temperature_rows(year: int, means: list[float]) -> list[str]:
    rows = []
    for m in range(1, 13):
        n = calendar.monthrange(year, m)[1]
        for d in range(1, n + 1):
            # symmetric around the month's mean: Σ_d (d - (n + 1)/2) = 0
            value = round(means[m - 1] + 0.1 * (d - (n + 1) / 2), 2)
            day = pd.Timestamp(year, m, d)
            rows.append(f"{day:%Y-%m-%d} 00:00:01;{day + pd.Timedelta(days=1):%Y-%m-%d} 00:00:00;{day:%Y-%m-%d};{value};G;;")
    return rows


def test_daily_temperature_is_averaged_per_month(tmp_path: Path) -> None:
    path = write_smhi(tmp_path / "t2.csv", 2, _daily_temperature_rows(2018, TEMP_2018) + _daily_temperature_rows(2019, TEMP_2019))
    ds = import_smhi([PRECIP], [path], [], sunshine_table=SUN_TABLE, n_hours=8)
    # values rounded to 0.01 °C keep the symmetry (±0.05 steps), so the means are the monthly fixture's values
    np.testing.assert_allclose(ds.season("2018").air_temperature_c, TEMP_2018, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ds.season("2019").air_temperature_c, TEMP_2019, rtol=0, atol=1e-9)
    assert ds.season("2018").heat_index == pytest.approx(thornthwaite_heat_index(TEMP_2018), rel=1e-9)


def test_daily_temperature_month_with_missing_days_is_an_error(tmp_path: Path) -> None:
    rows = _daily_temperature_rows(2018, TEMP_2018) + _daily_temperature_rows(2019, TEMP_2019)
    del rows[40]  # 10 February 2018
    path = write_smhi(tmp_path / "t2.csv", 2, rows)
    with pytest.raises(WeatherDataError, match="all 28 days of the month, found 27") as info:
        import_smhi([PRECIP], [path], [], sunshine_table=SUN_TABLE, n_hours=8)
    assert info.value.value == "2018-02"


def _sunshine_rows(year: int) -> list[str]:
    """March…October: m hours of full sunshine a day in month m (10:00… UTC), plus 1800 s on 1 March 09:00–10:00.

    A sum stamped t covers [t − 1 h, t), so the hour starting 31 October 23:00 is stamped 1 November 00:00.
    """
    rows = []
    for m in range(3, 11):
        for d in range(1, calendar.monthrange(year, m)[1] + 1):
            for h in range(24):
                seconds = 3600 if 10 <= h < 10 + m else 0
                if (m, d, h) == (3, 1, 9):
                    seconds = 1800
                stamp = pd.Timestamp(year, m, d, h) + pd.Timedelta(hours=1)
                rows.append(f"{stamp:%Y-%m-%d;%H:%M:%S};{seconds};G;;")
    return rows


def test_sunshine_duration_gives_monthly_sunshine_factor(tmp_path: Path) -> None:
    path = write_smhi(tmp_path / "sun.csv", 10, _sunshine_rows(2018) + _sunshine_rows(2019))
    ds = import_smhi([PRECIP], [TEMP], [path], n_hours=8)
    k = ds.season("2018").sunshine_factor
    # March: (31 × 3 h + 0.5 h) / 31 d / 12 h = 93.5 / 372 = 0.251344…; April: 4 h/d / 12 h = 1/3; …
    assert k[2] == pytest.approx(93.5 / 372, rel=1e-12)
    np.testing.assert_allclose(k[3:10], [m / 12 for m in range(4, 11)], rtol=1e-12)
    assert np.isnan(k[0]) and np.isnan(k[10])  # no data outside March…October
    assert ds.metadata["quality"]["sunshine"] == {"G": 2 * 245 * 24, "Y": 0, "R": 0}


def test_sunshine_is_needed_from_files_or_a_table(tmp_path: Path) -> None:
    with pytest.raises(WeatherDataError, match="sunshine factors are needed"):
        import_smhi([PRECIP], [TEMP], [], n_hours=8)
    path = write_smhi(tmp_path / "sun.csv", 10, _sunshine_rows(2018))  # 2019 missing
    with pytest.raises(WeatherDataError, match="no sunshine factor") as info:
        import_smhi([PRECIP], [TEMP], [path], n_hours=8)
    assert info.value.value == "2019-03"
    ds = import_smhi([PRECIP], [TEMP], [path], sunshine_table=SUN_TABLE, n_hours=8)
    assert ds.season("2019").sunshine_factor[2] == 0.4  # from the table's 2019 row
    assert ds.season("2018").sunshine_factor[3] == pytest.approx(4 / 12, rel=1e-12)  # from the file


def test_a_file_of_the_wrong_parameter_is_rejected() -> None:
    with pytest.raises(WeatherDataError, match="temperature file must hold SMHI parameter 22 or 2"):
        import_smhi([PRECIP], [PRECIP], [], sunshine_table=SUN_TABLE, n_hours=8)


def test_metadata_records_stations_licence_and_file_hashes_and_round_trips(tmp_path: Path) -> None:
    ds = import_fixture()
    meta = ds.metadata
    assert meta["licence"] == "SMHI open data, CC BY 4.0"
    assert meta["time_zone"] == "Europe/Stockholm"
    assert meta["provenance"]["kind"] == "observed"
    assert "imported_at" not in meta["provenance"]
    files = {f["name"]: f for f in meta["provenance"]["files"]}
    assert files[PRECIP.name]["sha256"] == hashlib.sha256(PRECIP.read_bytes()).hexdigest()
    assert {st["name"] for st in meta["stations"]} == {"Uppsala Aut"}
    assert meta["stations"][0]["latitude"] == 59.8471
    assert meta["quality"]["precipitation"] == {"G": 19, "Y": 1, "R": 1}
    # a second import of the same files gives the same metadata (deterministic)
    assert import_fixture().metadata == meta
    loaded = WeatherDataset.load(ds.save(tmp_path / "ds"))
    assert loaded.metadata == meta
    assert loaded.content_hash() == ds.content_hash()
