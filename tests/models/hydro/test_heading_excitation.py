"""Wave excitation at a heading: beam seas are the record's (today's numbers), head and following
seas put no roll on a port-starboard symmetric hull, 60 degrees lies between and matches a direct
Capytaine run; the cache; the radiation coefficients at the encounter frequency.

The solves need the ``bem`` extra (Capytaine) and are marked slow (small meshes, two periods).
"""
import numpy as np
import pytest

from gyrostab.models.craft import Craft
from gyrostab.models.errors import GyrostabError, ParameterError
from gyrostab.models.hull.hulls import box_hull, load_hull
from gyrostab.models.hydro.coefficients import (
    heading_excitation,
    heading_grid,
    hydro_coefficients,
    shipped_records,
)
from gyrostab.models.hydro.excitation import BEMExcitation
from gyrostab.models.hydro.forward_speed import radiation_at_encounter, stf_transom_terms
from gyrostab.models.hydro.wetted_mesh import wetted_mesh

RHO = 1025.0
BOX = dict(displacement_kg=300.0, kg_m=0.3, lcg_m=None, water_density=RHO,
           periods_s=[1.0, 2.0], panels=200)


def test_beam_seas_are_the_shipped_record_without_capytaine(cache, no_capytaine, preset):
    s = preset("newt-stockholm")
    v = s.vessel
    hull = load_hull(v.hull, v.length, v.width, v.height)
    he = heading_excitation(hull, s.displacement_kg, v.kg, v.lcg_m, v.water_density)
    assert he.sources == ("record",) and list(he.headings_deg) == [90.0]
    rec = next(r for r in shipped_records() if r.get("preset") == "newt-stockholm"
               and r["key"]["displacement_kg"] == s.displacement_kg)   # the preset's own loading
    np.testing.assert_array_equal(he.at(90.0).real, np.asarray(rec["excitation"]["real"]))
    np.testing.assert_array_equal(he.at(90.0).imag, np.asarray(rec["excitation"]["imag"]))
    # the same transfer function the simulator's BEM loads use, to the bit
    a = he.transfer(90.0)
    b = BEMExcitation.from_coefficients(Craft.from_scenario(s).coefficients).transfer
    np.testing.assert_array_equal(a.amplitude, b.amplitude)
    np.testing.assert_array_equal(a.phase, b.phase)
    with pytest.raises(GyrostabError, match=r"gyrostab\[bem\]"):   # not a shipped heading
        heading_excitation(hull, s.displacement_kg, v.kg, v.lcg_m, v.water_density,
                           headings_deg=[90.0, 45.0])


def test_heading_grid_and_lookups_name_the_heading():
    assert list(heading_grid([180, -90, 90.0, 450, 0])) == [0.0, 90.0, 180.0, 270.0]
    with pytest.raises(ParameterError, match="heading_deg"):
        heading_grid([float("nan")])
    with pytest.raises(ParameterError, match="headings_deg"):
        heading_grid([])


#: The tests that read ``box_headings`` run on one worker (``--dist loadgroup``,
#: pyproject.toml), so its solves are made once, not on each worker.
BOX_HEADINGS = pytest.mark.xdist_group("box-headings")


@pytest.fixture(scope="module")
def box_headings(tmp_path_factory):
    """The small box at 0, 60, 90 and 180 degrees (one radiation record, three diffractions)."""
    pytest.importorskip("capytaine")
    mp = pytest.MonkeyPatch()
    mp.setenv("GYROSTAB_CACHE", str(tmp_path_factory.mktemp("cache")))
    try:
        hull = box_hull(2.0, 0.8, 1.0)
        he = heading_excitation(hull, headings_deg=[0.0, 60.0, 90.0, 180.0], **BOX)
        again = heading_excitation(hull, headings_deg=[60.0, 90.0, 180.0], **BOX)
        rec = hydro_coefficients(hull, **BOX)
    finally:
        mp.undo()
    return hull, he, again, rec


@pytest.mark.slow
@BOX_HEADINGS
def test_beam_seas_equal_the_record_and_a_fresh_solve(box_headings):
    from gyrostab.models.hydro import bem

    hull, he, _, rec = box_headings
    assert he.sources == ("solve", "solve", "record", "solve")
    np.testing.assert_array_equal(he.at(90.0), rec.excitation)
    mesh = wetted_mesh(hull, 300.0, 0.3, None, RHO, BOX["periods_s"], BOX["panels"])
    fresh = bem.solve_excitation(mesh, BOX["periods_s"], 9.81, [90.0])
    np.testing.assert_allclose(fresh["excitation"][0], rec.excitation, rtol=1e-12, atol=0)


@pytest.mark.slow
@BOX_HEADINGS
def test_head_and_following_seas_put_no_roll_on_a_symmetric_hull(box_headings):
    _, he, _, rec = box_headings
    beam = np.abs(he.at(90.0))
    for h in (0.0, 180.0):
        X = np.abs(he.at(h))
        assert np.all(X[:, 1] < 1e-9 * beam[:, 1])      # measured ~1e-13 N m/m of ~450
        assert np.all(X[:, 0] < 1e-9 * beam[:, 0])      # and no sway force


@pytest.mark.slow
@BOX_HEADINGS
def test_sixty_degrees_lies_between_and_matches_a_direct_capytaine_run(box_headings):
    cpt = pytest.importorskip("capytaine")
    from capytaine.bem.airy_waves import froude_krylov_force

    from gyrostab.models.hydro import bem
    from gyrostab.models.hydro.wetted_mesh import first_irregular_frequency

    hull, he, again, _ = box_headings
    roll60, roll90 = np.abs(he.at(60.0)[:, 1]), np.abs(he.at(90.0)[:, 1])
    assert np.all(roll60 > 0.1 * roll90) and np.all(roll60 < roll90)   # 275 / 452, 70 / 79
    # the same problem set up by hand with Capytaine's API
    mesh = wetted_mesh(hull, 300.0, 0.3, None, RHO, BOX["periods_s"], BOX["panels"])
    m = cpt.Mesh(mesh.vertices, mesh.faces)
    lid = m.generate_lid(z=0.0)
    # the lid from LID_FROM times the first irregular frequency up, as the solve sets it
    lid_omega = bem.LID_FROM * first_irregular_frequency(mesh, 9.81)

    def body(with_lid):
        return cpt.FloatingBody(mesh=m, lid_mesh=lid if with_lid else None,
                                dofs=cpt.rigid_body_dofs(only=["Sway", "Roll"],
                                                         rotation_center=mesh.rotation_center),
                                center_of_mass=mesh.rotation_center)
    solver = cpt.BEMSolver()
    for i, T in enumerate(BOX["periods_s"]):
        pb = cpt.DiffractionProblem(body=body(2 * np.pi / T >= lid_omega), period=T, rho=RHO,
                                    g=9.81,
                                    wave_direction=np.pi / 3)
        res = solver.solve(pb)
        fk = froude_krylov_force(pb)
        for j, dof in enumerate(("Sway", "Roll")):
            assert he.at(60.0)[i, j] == pytest.approx(fk[dof] + res.forces[dof], rel=1e-9)
    # a second call reads the cache, to the bit
    assert again.sources == ("cache", "record", "cache")
    np.testing.assert_array_equal(again.at(60.0), he.at(60.0))


def test_radiation_at_encounter_interpolates_the_record(cache, no_capytaine, preset):
    c = Craft.from_scenario(preset("newt-stockholm")).coefficients
    w = 2 * np.pi / c.periods_s
    A, B = radiation_at_encounter(c, w[[3, 7]])
    np.testing.assert_allclose(A, c.added_mass[[3, 7]], rtol=1e-12)
    np.testing.assert_allclose(B, c.damping[[3, 7]], rtol=1e-12)
    mid = 0.5 * (w[3] + w[4])
    A_mid, _ = radiation_at_encounter(c, mid)
    np.testing.assert_allclose(A_mid, 0.5 * (c.added_mass[3] + c.added_mass[4]), rtol=1e-12)
    with pytest.raises(ParameterError, match="omega_e"):
        radiation_at_encounter(c, 1.01 * w.max())


def test_stf_transom_terms_vanish_at_rest_and_grow_with_speed():
    a, b = np.array([[10.0, 1.0], [1.0, 0.5]]), np.array([[4.0, 0.2], [0.2, 0.1]])
    dA, dB = stf_transom_terms(a, b, 0.0, 3.0)
    assert not dA.any() and not dB.any()
    dA, dB = stf_transom_terms(a, b, 2.0, 3.0)
    np.testing.assert_allclose(dA, -2.0 / 9.0 * b)
    np.testing.assert_allclose(dB, 2.0 * a)
    with pytest.raises(ParameterError, match="speed_m_s"):
        stf_transom_terms(a, b, -1.0, 3.0)


def test_the_heading_convention_is_capytaines_wave_direction():
    cpt = pytest.importorskip("capytaine")
    from gyrostab.models.sea.encounter import encounter_frequency

    for beta in (0.0, 30.0, 90.0, 150.0, 180.0, 250.0):
        pb = cpt.DiffractionProblem(body=None, omega=2.0, forward_speed=3.0, g=9.81,
                                    wave_direction=np.radians(beta))
        assert abs(encounter_frequency(2.0, 3.0, beta)) == pytest.approx(
            float(pb.encounter_omega), rel=1e-14)


@pytest.mark.slow
@BOX_HEADINGS
def test_the_mirror_heading_of_a_symmetric_hull_is_a_direct_solve(box_headings):
    from gyrostab.models.hydro import bem

    hull, he, _, _ = box_headings
    mesh = wetted_mesh(hull, 300.0, 0.3, None, RHO, BOX["periods_s"], BOX["panels"])
    assert mesh.symmetric
    direct = bem.solve_excitation(mesh, BOX["periods_s"], 9.81, [300.0, 270.0])["excitation"]
    mirror = heading_excitation(hull, headings_deg=[270.0, 300.0], use_cache=False, **BOX)
    assert mirror.sources == ("mirror", "mirror")
    # sway and roll change sign between 60 and 300 deg (and 90 and 270): 1e-12 of the amplitude
    np.testing.assert_allclose(mirror.at(300.0), direct[0], rtol=0, atol=1e-12 * np.abs(
        direct[0]).max())
    np.testing.assert_allclose(mirror.at(270.0), direct[1], rtol=0, atol=1e-12 * np.abs(
        direct[1]).max())
    np.testing.assert_array_equal(mirror.at(300.0), -he.at(60.0))


def test_newt_headings_are_shipped_round_the_circle(cache, no_capytaine, preset):
    s = preset("newt-stockholm")
    v = s.vessel
    hull = load_hull(v.hull, v.length, v.width, v.height)
    he = heading_excitation(hull, s.displacement_kg, v.kg, v.lcg_m, v.water_density,
                            headings_deg=np.arange(0.0, 360.0, 30.0))
    assert he.sources == ("shipped",) * 3 + ("record",) + ("shipped",) * 3 + ("mirror",) * 5
    beam = np.abs(he.at(90.0)[:, 1])
    # head and following seas: no roll but the solve's numerical asymmetry (measured at most
    # 5e-6 of the beam-sea moment; 1e-13 on the box)
    assert np.all(np.abs(he.at(180.0)[:, 1]) < 1e-5 * beam)
    assert np.all(np.abs(he.at(0.0)[:, 1]) < 1e-5 * beam)
    assert np.all(np.abs(he.at(60.0)[:, 1]) < beam)                  # oblique: less
    np.testing.assert_array_equal(he.at(240.0), -he.at(120.0))


@pytest.mark.slow
def test_shipped_newt_headings_equal_a_fresh_solve(preset):
    pytest.importorskip("capytaine")
    from gyrostab.models.hydro import bem
    from gyrostab.models.hydro.coefficients import period_grid

    s = preset("newt-stockholm")
    v = s.vessel
    hull = load_hull(v.hull, v.length, v.width, v.height)
    he = heading_excitation(hull, s.displacement_kg, v.kg, v.lcg_m, v.water_density,
                            headings_deg=[60.0], use_cache=False)
    assert he.sources == ("shipped",)
    grid = period_grid()
    few = grid[[0, 12]]                       # 0.8 s keeps the default panel size, so the mesh
    full = wetted_mesh(hull, s.displacement_kg, v.kg, v.lcg_m, v.water_density, grid)
    mesh = wetted_mesh(hull, s.displacement_kg, v.kg, v.lcg_m, v.water_density, few)
    assert mesh.sha256() == full.sha256()
    fresh = bem.solve_excitation(mesh, few, 9.81, [60.0])["excitation"][0]
    np.testing.assert_allclose(he.at(60.0)[[0, 12]], fresh, rtol=1e-9)
