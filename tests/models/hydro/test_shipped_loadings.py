"""The shipped NEWT records chain over the loadings the sizing's candidates and the
mass-endurance front float at (0.5 to 40 kg flywheels with their whole unit aboard): every such
craft finds a shipped record and its heading data, so the default install (no Capytaine) runs
them."""
import pytest

from gyrostab.models.config.scenario import load_scenario
from gyrostab.models.craft import Craft
from gyrostab.models.hydro import bem
from gyrostab.studies.analyses.endurance import unit_mass_kg


@pytest.fixture
def no_capytaine(monkeypatch):
    """Any BEM solve fails, as in an install without the bem extra."""
    def refuse(*args, **kwargs):
        raise AssertionError("a BEM solve was asked for")
    monkeypatch.setattr(bem, "solve", refuse)
    monkeypatch.setattr(bem, "solve_excitation", refuse)


@pytest.mark.parametrize("mass_kg", [0.5, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0])
def test_front_loadings_find_a_shipped_record_and_its_headings(no_capytaine, mass_kg):
    base = Craft.from_scenario(load_scenario("newt-stockholm"))
    craft = base.with_changes(gyro={"mass": mass_kg, "unit_mass": unit_mass_kg(mass_kg)})
    c = craft.coefficients
    assert c.source == "shipped"
    # the record serves a loading within 5 % of the displacement (docs/hydro_model.md#loading)
    assert abs(c.displacement_kg - craft.loading.displacement_kg) <= \
        0.05 * craft.loading.displacement_kg
    head = craft.with_changes(course={"heading_deg": 60.0})
    assert head.excitation.omega_range == pytest.approx(craft.excitation.omega_range)
