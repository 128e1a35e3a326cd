"""The design structure matrix is read from the built OpenMDAO model: for every shipped configuration,
at its own fidelity, at the other aero method and with the stability stage, the couplings the
disciplines declare (mdao.dsm.Discipline.declares, in vocabulary names) are exactly the model's
connections between its disciplines, no more and no fewer; and every promoted variable of the model
is in the vocabulary with the vocabulary's units."""
import pytest

from components.vocabulary import lookup
from mdao.config import load_aircraft
from mdao.dsm import context_of, declared_couplings, matrix_of, matrix_text

from tests.conftest import CONFIGS

CASES = [(name, None) for name in ("cantilever", "sbw", "tbw", "tbw2", "p92j", "asw24")]
CASES += [("tbw", {"stability": "derivatives"}), ("p92j", {"aero": "vlm"}),
          ("asw24", {"stability": "derivatives"}), ("sbw", {"aero": "lifting_line"})]


@pytest.mark.parametrize("name, override", CASES, ids=[f"{n}-{o}" if o else n for n, o in CASES])
def test_declared_couplings_are_the_model_connections(name, override):
    ac = load_aircraft(CONFIGS / name)
    matrix, prob = matrix_of(ac, override)
    declared = declared_couplings(context_of(ac, override), matrix.in_group)
    assert matrix.couplings == declared
    text = matrix_text(matrix)
    for (a, b), names in matrix.couplings.items():
        assert f"{a} -> {b}: {', '.join(names)}" in text
    # every promoted variable is in the vocabulary, with its units
    meta = prob.model.get_io_metadata(iotypes=("input", "output"), metadata_keys=["units"], return_rel_names=False)
    for m in meta.values():
        entry = lookup(m["prom_name"])
        if not entry.discrete:
            assert m["units"] == entry.units, m["prom_name"]


def test_absent_and_outside_stages_are_listed_not_built():
    """Trim (a coupled block) and the simulation (outside the group) appear as ABSENT until built; the
    stability stage appears only when chosen."""
    ac = load_aircraft(CONFIGS / "tbw")
    matrix, _ = matrix_of(ac)
    text = matrix_text(matrix)
    assert "trim: balance [ABSENT, coupled block 'trim']" in text
    assert "simulation: six_dof [ABSENT]" in text
    assert [r.name for r in matrix.in_group] == ["flight", "geometry", "aero", "drag"]
    matrix, _ = matrix_of(ac, {"stability": "derivatives"})
    assert ("geometry", "stability") in matrix.couplings


def test_kt_is_refused_in_the_group_not_replaced():
    """The group's VLM has partials for Prandtl-Glauert only: asking for Karman-Tsien there is an
    error naming the alternatives (it used to run pg silently)."""
    ac = load_aircraft(CONFIGS / "tbw")
    with pytest.raises(ValueError, match="compressibility 'kt' has no partials"):
        matrix_of(ac, {"aero": {"compressibility": "kt"}})
