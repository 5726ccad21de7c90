"""The ingredient table (csph_cli/ingredients.py) is the one declaration of every `sph` key: the
schema, the presets, `Physics` and the parameter array are made from it, what each row says it
reaches exists, and a built model carries each row's values at the row's indices."""

from __future__ import annotations

import re
from dataclasses import fields

import pytest

from csph_cli import ingredients as ing
from csph_cli.case import case_from_dict
from csph_cli.case.presets import PRESETS
from csph_cli.case.schema import SPH
from csph_cli.model import model as model_module
from csph_cli.model import params as pm
from csph_cli.run.assemble import build_model
from csph_cli.scene import build_scene

NAMES = [row.name for row in ing.INGREDIENTS]


def test_every_ingredient_is_one_schema_field_one_preset_entry_and_one_physics_field():
    assert list(SPH.model_fields) == ["scheme", *NAMES]
    for scheme in ing.SCHEMES:
        assert list(PRESETS[scheme]) == NAMES
        assert PRESETS[scheme] == ing.preset(scheme)
    assert set(NAMES) <= {f.name for f in fields(model_module.Physics)}


def test_the_schema_takes_what_the_table_allows_and_refuses_the_rest():
    from csph_cli.case.loader import CaseError

    base = {"name": "t", "fluid": {"spacing": 0.05, "depth": 0.3}, "time": {"end": 0.1},
            "geometry": {"walls": [[[0, 0.6], [0, 0], [1, 0], [1, 0.6]]]}}
    for row in ing.INGREDIENTS:
        if isinstance(row.allowed, ing.Choice):
            for word in row.allowed.words:
                sph = {row.name: word}
                if row.name == "paddle_boundary" and word == "mdbc":
                    sph["boundary"] = "dynamic"
                assert getattr(case_from_dict({**base, "sph": sph}).sph, row.name) == word
            with pytest.raises(CaseError, match=row.name):
                case_from_dict({**base, "sph": {row.name: "no_such_word"}})
        elif isinstance(row.allowed, ing.Number) and row.allowed.high is not None:
            with pytest.raises(CaseError, match=row.name):
                case_from_dict({**base, "sph": {row.name: row.allowed.high + 1}})


def test_every_index_the_table_names_is_one_of_the_parameter_array_and_none_is_shared():
    names = ing.parameter_names()
    assert len(names) == len(set(names))
    assert set(names).isdisjoint(pm.RUN_NAMES)
    assert len(pm.NAMES) == pm.NPARAMS == len(set(pm.NAMES))
    for name in names:
        assert getattr(pm, name) == pm.NAMES.index(name)


def test_a_choice_reaches_the_compiled_code_as_its_index_among_the_words():
    assert (pm.BOUNDARY_LENNARD_JONES, pm.BOUNDARY_DYNAMIC, pm.BOUNDARY_MDBC) == (0, 1, 2)
    assert (pm.KERNEL_CUBIC, pm.KERNEL_WENDLAND) == (0, 1)
    assert (pm.INTEGRATOR_PREDICTOR_CORRECTOR, pm.INTEGRATOR_SYMPLECTIC,
            pm.INTEGRATOR_PEC) == (0, 1, 2)
    assert (pm.DIFFUSION_NONE, pm.DIFFUSION_MOLTENI, pm.DIFFUSION_FOURTAKAS) == (0, 1, 3)


def _model(**sph):
    case = case_from_dict({
        "name": "t", "fluid": {"spacing": 0.05, "depth": 0.3}, "time": {"end": 0.1},
        "geometry": {"walls": [[[0, 0.6], [0, 0], [2, 0], [2, 0.6]]],
                     "wavemaker": {"type": "flap", "x": 0.2, "top_z": 0.5, "period": 1.0,
                                   "height": 0.02}},
        "sph": sph})
    return case, build_model(case, build_scene(case))


@pytest.mark.parametrize("sph", [
    {"scheme": "paper"},
    {"scheme": "modern"},
    {"boundary": "dynamic", "paddle_boundary": "mdbc", "integrator": "symplectic",
     "density_diffusion": {"type": "antuono", "delta": 0.05},
     "shifting": {"coefficient": 1.0}, "lj": {"D": 3.0}, "density_range": [0.9, 1.1]},
], ids=["paper", "modern", "departures"])
def test_a_built_model_carries_each_ingredients_values_at_its_indices(sph):
    case, model = _model(**sph)
    ph = model.physics
    run = ing.Run(spacing=ph.spacing, rho_ref=ph.rho_ref,
                  g_depth=ph.gravity * (ph.depth + ph.wave_height), has_paddle=True)
    values = ing.parameter_values(case.sph.model_dump(), run)
    assert values  # every index the table fills
    for name, value in values.items():
        assert model.prm[getattr(pm, name)] == value, name
    assert model._integrator == getattr(pm, f"INTEGRATOR_{case.sph.integrator.upper()}")


def test_what_each_row_says_it_reaches_exists():
    """The `reaches` column names parameter indices (upper case) and model functions
    (module.function, then further functions of the same module): each is there."""
    import importlib
    from pathlib import Path

    package = Path(ing.__file__).parent
    physics = {f.name for f in fields(model_module.Physics)}
    for row in ing.INGREDIENTS:
        text = row.reaches.replace("<WORD>", "PEC")
        for path in re.findall(r"[\w/]+\.py", text):
            assert (package / path).is_file(), (row.name, path)
        for name in re.findall(r"Physics\.(\w+)", text):
            assert name in physics, (row.name, name)
        text = re.sub(r"[\w/]+\.py|Physics\.\w+", " ", text)
        module = None
        for token in re.findall(r"[A-Za-z_]\w*(?:\.\w+)?", text):
            if "." in token:
                mod, func = token.split(".")
                module = importlib.import_module(f"csph_cli.model.{mod}")
                assert hasattr(module, func), (row.name, token)
            elif token.isupper() and len(token) > 1:  # D, A: the symbols of a formula
                assert hasattr(pm, token), (row.name, token)
            elif "_" in token and token not in NAMES:
                assert token.islower() and hasattr(module, token), (row.name, token)
