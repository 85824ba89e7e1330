"""`gyrostab gz` through its own argparse parser (the full CLI needs every command module)."""
import argparse
import json

import numpy as np
import pytest

from gyrostab.models.errors import ParameterError
from gyrostab.models.hull import HULLS_DIR
from gyrostab.studies.commands import gz


def _run(argv, capsys):
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command")
    gz.register(sub)
    args = p.parse_args(["gz", *argv])
    rc = args.func(args)
    return rc, capsys.readouterr().out


def test_json_has_the_documented_keys(capsys):
    rc, out = _run(["--json", "--step", "5"], capsys)
    assert rc == 0
    d = json.loads(out)
    for key in ("hull", "displacement_kg", "draught_m", "trim_deg", "gm0_m", "angles_deg", "gz_m",
                "max_gz_m", "angle_of_max_gz_deg", "vanishing_angle_deg", "criteria", "passes",
                "required_gz_added_m"):
        assert key in d, key
    assert d["angles_deg"][-1] == 180 and len(d["gz_m"]) == 37
    assert d["draught_m"] == pytest.approx(450 / (1025 * 2.5), rel=1e-10)
    for c in d["criteria"]:
        assert set(c) >= {"name", "value", "required", "unit", "pass"}
    assert d["passes"] is False and d["required_gz_added_m"] > 0
    assert d["deck_edge_angle_deg"] is not None


def test_gz_added_and_plot(tmp_path, capsys):
    png = tmp_path / "gz.png"
    rc, out = _run(["--hull", str(HULLS_DIR / "thesis_box.bri"), "--gz-added", "0.1374",
                    "--plot", str(png)], capsys)
    assert rc == 0 and "with GZ_added = 0.1374 m: passes yes" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_families_tabulate_every_member(tmp_path, capsys):
    png = tmp_path / "fam.png"
    rc, out = _run(["--family", "mass=350,450", "--family", "kg=0.3,0.6", "--max-angle", "90",
                    "--json", "--plot", str(png)], capsys)
    d = json.loads(out)
    assert rc == 0 and len(d["members"]) == 4
    assert {tuple(m["family"].values()) for m in d["members"]} == {
        (350.0, 0.3), (350.0, 0.6), (450.0, 0.3), (450.0, 0.6)}
    assert png.exists()
    rc, out = _run(["--family", "beam=0.8,1.4", "--max-angle", "90"], capsys)
    assert "req_added_m" in out and out.count("\n") >= 4


def test_tabulated_curve_skips_geometry(tmp_path, capsys):
    a = np.arange(0, 181, 5.0)
    p = tmp_path / "curve.csv"
    p.write_text("heel_deg,gz_m\n" + "\n".join(
        f"{x},{0.4 * np.sin(np.radians(x))}" for x in a) + "\n")
    rc, out = _run(["--hull", str(p), "--json"], capsys)
    d = json.loads(out)
    assert d["tabulated"] and d["draught_m"] is None
    assert d["max_gz_m"] == pytest.approx(0.4)


def test_bad_family_key(capsys):
    with pytest.raises(ParameterError, match="family"):
        _run(["--family", "colour=1,2"], capsys)
