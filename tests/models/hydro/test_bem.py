"""BEM coefficients: wetted mesh, cache, shipped data, and the physics checks of issue 11.

The solves need the ``bem`` extra (Capytaine); they are skipped without it and marked slow.
Reference numbers (newt-round-bilge, 450 kg, KG 0.4 m; docs/hydrodynamics.md).
"""
import math

import numpy as np
import pytest

from gyrostab.models.errors import GyrostabError, ParameterError
from gyrostab.models.hull.hulls import box_hull, load_hull
from gyrostab.models.hull.mesh import hull_mesh
from gyrostab.models.hydro import bem
from gyrostab.models.hydro.coefficients import (
    cache_root,
    hydro_coefficients,
    parse_periods,
    period_grid,
    shipped_records,
)
from gyrostab.models.hydro.wetted_mesh import wetted_mesh, wetted_volume_m3
from gyrostab.studies.analyses.hydro import hydro_record

RHO, G = 1025.0, 9.81


# ------------------------------------------------------------------------- wetted mesh
def test_box_wetted_mesh_displaces_the_mass_exactly():
    w = wetted_mesh(box_hull(2.5, 1.0, 1.3), 450.0, 0.4, None, RHO, period_grid())
    assert wetted_volume_m3(w) == pytest.approx(450.0 / RHO, rel=1e-6)
    assert w.vertices[:, 2].max() == 0.0  # nothing above the free surface
    assert w.rotation_center == pytest.approx([0.0, 0.0, 0.4 - 450.0 / RHO / 2.5], abs=1e-12)
    assert 1200 <= w.panels <= 2000   # 1590: the draught sets the size (T / 5)


def _levels(v, mask, axis) -> int:
    """Panels between the distinct coordinates ``axis`` of the vertices ``v[mask]``."""
    return len(np.unique(np.round(v[mask, axis], 6))) - 1


@pytest.mark.parametrize("panels", [None, 3200])
def test_panels_follow_the_draught_and_refine_in_every_direction(panels):
    """The box (B/T 5.7): at least DRAUGHT_PANELS panels over the draught by default, and a
    given count (--convergence's 2N) refines along x, round the girth (so over the draught) and
    across the bottom alike."""
    from gyrostab.models.hydro.wetted_mesh import DRAUGHT_PANELS

    T = 450.0 / RHO / 2.5
    counts = []
    for n in (None, panels):
        w = wetted_mesh(box_hull(2.5, 1.0, 1.3), 450.0, 0.4, None, RHO, period_grid(), panels=n)
        v = w.vertices
        side = np.abs(np.abs(v[:, 1]) - 0.5) < 1e-9          # the box's sides, y = +-B/2
        bottom = np.abs(v[:, 2] + T) < 1e-9
        counts.append((w, (_levels(v, side, 2), _levels(v, side, 0), _levels(v, bottom, 1))))
    (base, base_n), (w, n) = counts
    assert base.panel_size_m <= T / DRAUGHT_PANELS + 1e-12
    assert n[0] >= DRAUGHT_PANELS
    ratio = base.panel_size_m / w.panel_size_m
    assert ratio == pytest.approx(math.sqrt(w.panels / base.panels), rel=0.15)
    for got, was in zip(n, base_n, strict=True):   # depth, along x, across the bottom
        assert got / was == pytest.approx(ratio, rel=0.25)


@pytest.mark.parametrize("source", ["sections", "mesh"])
def test_round_bilge_wetted_mesh_volume_converges(source):
    hull = load_hull("newt-round-bilge")
    if source == "mesh":
        hull = hull_mesh(hull)
    V = 450.0 / RHO
    errs = [abs(wetted_volume_m3(wetted_mesh(hull, 450.0, 0.4, None, RHO, period_grid(),
                                             panels=n)) / V - 1) for n in (400, 1600)]
    assert errs[1] < 4e-3
    assert errs[1] <= errs[0] + 1e-4


def test_mesh_hash_is_stable_and_names_the_loading():
    h = load_hull("newt-round-bilge")
    a = wetted_mesh(h, 450.0, 0.4, None, RHO, period_grid())
    b = wetted_mesh(load_hull("newt-round-bilge"), 450.0, 0.4, None, RHO, period_grid())
    c = wetted_mesh(h, 460.0, 0.4, None, RHO, period_grid())
    assert a.sha256() == b.sha256() != c.sha256()


def test_bad_periods_and_panels():
    with pytest.raises(ParameterError, match="periods"):
        parse_periods("8:1:30")
    with pytest.raises(ParameterError, match="periods"):
        parse_periods("1:8")
    assert parse_periods("1:2:3") == pytest.approx([1.0, 1.5, 2.0])
    with pytest.raises(ParameterError, match="panels"):
        wetted_mesh(box_hull(), 450.0, 0.4, None, RHO, period_grid(), panels=5)


# --------------------------------------------------------------- shipped data, no Capytaine
def test_default_study_runs_without_capytaine_on_shipped_data(cache, no_capytaine, preset):
    c, extra = hydro_record(preset("newt-stockholm"))
    assert c.source == "shipped" and c.cached
    assert c.capytaine_version  # the version the data came from
    assert len(c.periods_s) == 30
    # locked gyro: T = 2 pi sqrt((I + A44) / (m g GM0)), I = I_rho(0) of the model
    a44 = np.interp(extra["natural_roll_period_s"], c.periods_s, c.added_mass[:, 1, 1])
    T = 2 * math.pi * math.sqrt((extra["roll_inertia_kgm2"] + a44)
                                / (450.0 * G * extra["restoring_gm0_m"]))
    assert extra["natural_roll_period_s"] == pytest.approx(T, rel=1e-9)
    assert 2.0 < T < 3.0


def test_shipped_box_serves_the_thesis_presets(cache, no_capytaine, preset):
    c, _ = hydro_record(preset("thesis-water-a"))
    assert c.source == "shipped"
    assert {r["preset"] for r in shipped_records()} == {"thesis-water-a", "newt-stockholm"}


def test_new_hull_without_capytaine_names_the_extra(cache, no_capytaine):
    with pytest.raises(GyrostabError, match=r"gyrostab\[bem\]"):
        hydro_coefficients(box_hull(2.0, 0.8, 1.0), 300.0, 0.3, periods_s=[1.0, 2.0])


# ------------------------------------------------------------------- solves (Capytaine)
def _solve_or_skip(*args, **kw):
    pytest.importorskip("capytaine")
    return hydro_coefficients(*args, **kw)


@pytest.mark.slow
def test_cache_returns_the_solve_without_solving(cache, monkeypatch):
    args = (box_hull(2.0, 0.8, 1.0), 300.0, 0.3, None, RHO, [1.0, 2.0])
    first = _solve_or_skip(*args, panels=200)
    assert first.source == "solve"
    assert len(list(cache_root().glob("*.json"))) == 1
    solve = bem.solve

    def refuse(*a, **kw):
        raise AssertionError("solved again")

    monkeypatch.setattr(bem, "solve", refuse)  # the cached answer needs no BEM solve
    again = hydro_coefficients(*args, panels=200)
    assert again.source == "cache"
    np.testing.assert_array_equal(again.added_mass, first.added_mass)
    np.testing.assert_array_equal(again.excitation, first.excitation)
    monkeypatch.setattr(bem, "solve", solve)
    other = hydro_coefficients(*args[:-1], [1.0, 2.5], panels=200)  # other periods: new solve
    assert other.source == "solve"


#: The tests that read ``wide`` run on one worker (``--dist loadgroup``, pyproject.toml), so
#: its solve is made once, not on each worker.
WIDE = pytest.mark.xdist_group("bem-wide")


@pytest.fixture(scope="module")
def wide():
    """newt-round-bilge at 450 kg, KG 0.4 m over short to long waves (default panels: 874)."""
    pytest.importorskip("capytaine")
    periods = [0.6, 1.2, 1.6, 4.0, 12.0, 20.0]
    return hydro_coefficients(load_hull("newt-round-bilge"), 450.0, 0.4, None, RHO, periods,
                              use_cache=False, use_shipped=False)


@pytest.mark.slow
@WIDE
def test_damping_positive_and_vanishing_at_both_ends(wide):
    B22, B44 = wide.damping[:, 0, 0], wide.damping[:, 1, 1]
    assert np.all(B22 > 0) and np.all(B44 > 0)
    peak = B44.max()
    assert B44[0] < 0.2 * peak          # measured 0.12 at 0.6 s (peak near 1.2 s)
    assert B44[-1] < 1e-5 * peak        # measured 9e-8 at 20 s
    assert B22[-1] < 1e-5 * B22.max()


@pytest.mark.slow
@WIDE
def test_added_inertia_has_a_finite_long_wave_limit(wide):
    a44 = wide.added_mass[:, 1, 1]
    assert abs(a44[-1] - a44[-2]) < 0.005 * a44[-1]   # 12 s vs 20 s: measured 0.12 %
    assert 4.0 < a44[-1] < 8.0


@pytest.mark.slow
@WIDE
def test_froude_krylov_roll_long_wave_limit(wide):
    """|FK roll moment about G| -> rho g V GM0 k zeta_a: in long waves the hull feels the wave
    slope k zeta_a as a heel (the wave-slope roll moment, Principles of Naval Architecture
    Vol. III, SNAME 1989, "Motions in Waves")."""
    T = wide.periods_s[-1]
    k = (2 * math.pi / T) ** 2 / G
    ref = RHO * G * wide.volume_m3 * wide.gm0_m * k
    # measured 0.4 % low at 874 panels (the panels cut the bilge: V and GM lower)
    assert abs(wide.froude_krylov[-1, 1]) == pytest.approx(ref, rel=0.02)


@pytest.mark.slow
@WIDE
def test_haskind_agrees_with_diffraction(wide):
    for j in (0, 1):
        X, H = wide.excitation[:, j], wide.haskind[:, j]
        assert np.abs(H - X).max() < 0.02 * np.abs(X).max()   # measured <= 0.54 %


@pytest.mark.slow
def test_panel_convergence_n_to_2n():
    """874 -> 1656 panels at 1.6 and 2.5 s: A22 0.6 %, A44 0.2 %, B44 0.9 %, |X4| 0.3 %
    (measured; docs/hydrodynamics.md has the table)."""
    pytest.importorskip("capytaine")
    hull = load_hull("newt-round-bilge")
    per = [1.6, 2.5]
    a = hydro_coefficients(hull, 450.0, 0.4, None, RHO, per, use_cache=False)
    b = hydro_coefficients(hull, 450.0, 0.4, None, RHO, per, panels=2 * a.panels,
                           use_cache=False)
    assert b.panels >= 1.8 * a.panels

    def rel(x, y):
        return float(np.max(np.abs(y - x)) / np.max(np.abs(x)))

    assert rel(a.added_mass[:, 0, 0], b.added_mass[:, 0, 0]) < 0.03
    assert rel(a.added_mass[:, 1, 1], b.added_mass[:, 1, 1]) < 0.03
    assert rel(a.damping[:, 1, 1], b.damping[:, 1, 1]) < 0.03
    assert rel(np.abs(a.excitation[:, 1]), np.abs(b.excitation[:, 1])) < 0.03


@pytest.mark.slow
def test_box_roll_damping_about_g_agrees_with_twice_the_panels():
    """The thesis box (2.5 x 1.0 m, 450 kg, KG 0.4 m), whose roll damping about G is a 1-14 %
    residual of cancelling sway and roll terms: the default mesh (1590 panels, five over the
    draught) against twice the panels at 1.2 and 1.6 s, within 5 % (measured 1.7 % and 4.3 %;
    5018 panels give 7.47 and 0.546 N m s, docs/hydrodynamics.md#panel-convergence)."""
    pytest.importorskip("capytaine")
    hull = box_hull(2.5, 1.0, 1.3)
    per = [1.2, 1.6]
    a = hydro_coefficients(hull, 450.0, 0.4, None, RHO, per, use_cache=False, use_shipped=False)
    b = hydro_coefficients(hull, 450.0, 0.4, None, RHO, per, panels=2 * a.panels,
                           use_cache=False, use_shipped=False)
    assert b.panels >= 1.5 * a.panels
    B44a, B44b = a.damping[:, 1, 1], b.damping[:, 1, 1]
    assert np.all(B44a > 0) and np.all(B44b > 0)
    np.testing.assert_allclose(B44a, B44b, rtol=0.05)
    assert B44a == pytest.approx([7.52, 0.5575], rel=0.01)   # the default mesh's values


@pytest.mark.slow
def test_shipped_data_matches_a_fresh_solve():
    """Three of the 30 shipped periods (0.8 s kept: it sets the panel size, so the mesh hash is
    the shipped one) solved again agree with the shipped numbers."""
    pytest.importorskip("capytaine")
    rec = next(r for r in shipped_records() if r["preset"] == "newt-stockholm"
               and r["key"]["displacement_kg"] == 450.0)   # the preset's own loading
    periods = np.asarray(rec["key"]["periods_s"])
    idx = [0, 12, 29]
    hull = load_hull("newt-round-bilge", 2.5, 1.0, 1.3)  # as the preset loads it (beam 1.0 m)
    fresh = hydro_coefficients(hull, 450.0, 0.4, None, RHO,
                               periods[idx], use_cache=False, use_shipped=False)
    assert fresh.mesh_sha256 == rec["key"]["mesh_sha256"]
    np.testing.assert_allclose(fresh.added_mass, np.asarray(rec["added_mass"])[idx], rtol=1e-6,
                               atol=1e-9)
    np.testing.assert_allclose(fresh.damping, np.asarray(rec["damping"])[idx], rtol=1e-6,
                               atol=1e-9)
    X = np.asarray(rec["excitation"]["real"]) + 1j * np.asarray(rec["excitation"]["imag"])
    np.testing.assert_allclose(fresh.excitation, X[idx], rtol=1e-6, atol=1e-9)


@pytest.mark.slow
def test_mesh_file_hull_agrees_with_its_sections(tmp_path):
    """The box as an STL file (clipped and refined triangles) against the box's structured
    quads: the same coefficients within the discretisation, 5 % at 500 target panels
    (measured: sway added mass 0.9 %, roll added inertia 2.0 %, sway excitation 0.24 %; at 900
    panels 0.3, 1.4 and 0.2 % for 3.6 times the solve time)."""
    pytest.importorskip("capytaine")
    from gyrostab.models.hull.mesh import write_mesh_file

    path = write_mesh_file(hull_mesh(box_hull(2.5, 1.0, 1.3)), tmp_path / "box.stl")
    per = [1.6, 2.5]
    a = hydro_coefficients(box_hull(2.5, 1.0, 1.3), 450.0, 0.4, None, RHO, per, panels=500,
                           use_cache=False)
    b = hydro_coefficients(load_hull(str(path)), 450.0, 0.4, None, RHO, per, panels=500,
                           use_cache=False)
    np.testing.assert_allclose(b.added_mass[:, 0, 0], a.added_mass[:, 0, 0], rtol=0.05)
    np.testing.assert_allclose(b.added_mass[:, 1, 1], a.added_mass[:, 1, 1], rtol=0.05)
    np.testing.assert_allclose(np.abs(b.excitation[:, 0]), np.abs(a.excitation[:, 0]), rtol=0.05)


def _lopsided_box(tmp_path):
    """The box with its starboard bilge moved inboard by 0.15 m: not port-starboard symmetric."""
    from gyrostab.models.hull.mesh import MeshHull, write_mesh_file

    m = hull_mesh(box_hull(2.5, 1.0, 1.3))
    v = m.vertices.copy()
    v[(np.abs(v[:, 1] - 0.5) < 1e-12) & (np.abs(v[:, 2]) < 1e-12), 1] = 0.35
    return load_hull(str(write_mesh_file(MeshHull("lopsided", v, m.faces), tmp_path / "l.stl")))


def test_symmetry_decides_the_heave_dof(tmp_path):
    sym = wetted_mesh(load_hull("newt-round-bilge"), 450.0, 0.4, None, RHO, period_grid())
    box_stl = wetted_mesh(hull_mesh(box_hull()), 450.0, 0.4, None, RHO, period_grid())
    lop = wetted_mesh(_lopsided_box(tmp_path), 400.0, 0.4, None, RHO, period_grid())
    assert sym.symmetric and box_stl.symmetric and not lop.symmetric


@pytest.mark.slow
def test_asymmetric_hull_gets_heave_coupling(tmp_path):
    pytest.importorskip("capytaine")
    c = hydro_coefficients(_lopsided_box(tmp_path), 400.0, 0.4, None, RHO, [1.6, 2.5],
                           panels=300, use_cache=False)
    d = c.to_dict()
    assert d["dofs"] == ["sway", "roll", "heave"]
    assert c.added_mass.shape == (2, 3, 3)
    assert np.all(d["added_mass_heave_kg"] > 0) and np.all(d["damping_heave_Ns_per_m"] > 0)
    # the lopsided bottom couples heave with roll: not small against the symmetric terms
    assert np.abs(d["added_mass_heave_roll_kgm"]).min() > 1.0
