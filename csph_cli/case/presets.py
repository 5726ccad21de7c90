"""The scheme presets of `sph.scheme`, each a column of the ingredient table
(csph_cli/ingredients.py). A key given beside a preset overrides that one ingredient;
docs/theory/method.md says why `modern` is what it is (measured in
docs/notes/2026-12-fidelity.md).
"""

from ..ingredients import preset

# Yeganeh-Bakhtiary, Houshangi & Kazemi (2010), exactly
PAPER = preset("paper")
# Wendland C2 with h = 2.0 dx, Fourtakas density diffusion, no XSPH and no Shepard filter
# (DualSPHysics' wave settings), stepped by predict-evaluate-correct with one rate evaluation a
# step (as accurate as the symplectic scheme on the propagation test, at half the cost); water's
# laminar viscosity instead of the artificial one (the waves keep 96.8 % of their height at 1 m
# against 94.3 % and lose 0.84 % per m at dx 0.02 against 1.15 %, the Zhang standing wave 89 %
# against 84 %, the whole stability matrix stays stable, at the same cost); numerical casualties
# retired; CFL 0.3 (as the paper's: a third fewer steps than 0.2 with the same waves, dam breaks
# and stability matrix). h = 2.0 dx instead of DualSPHysics' 1.7, since the contact guard at
# mDBC particles (mdbc_guard) holds their film: the flap makes its height (100.2 % at 1 m), the
# loss falls with dx (0.77 % per m at dx 0.02 against 1.14 %), the Zhang standing wave is within
# 5 % of H, at 1.05x the cost. The walls and the paddle are mDBC: still water stays still beside
# them (0.6 against 2-26 mm/s beside the dynamic boundary's walls at dx 0.03) and the water
# climbs a vertical wall (the run-up within 3.3 % of the standing wave against 94 % short: the
# dynamic boundary's dry particles above the water hold it off), and the contact guard's damping
# holds breaking run-up and overtopped water (docs/verification/loads.md,
# docs/verification/stability.md)
MODERN = preset("modern")

PRESETS = {"paper": PAPER, "modern": MODERN}

def overlay(base: dict, extra: dict) -> dict:
    """base with extra laid over it, mapping by mapping: `density_diffusion: {delta: 0.05}`
    beside `scheme: modern` keeps the preset's Fourtakas type and changes only delta."""
    out = dict(base)
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = overlay(out[key], value)
        else:
            out[key] = value
    return out
# measured (docs/notes/2026-12-fidelity.md): the modern scheme keeps the waves' height, survives
# the dam break's impacts and holds a still tank still; the paper's cases say `scheme: paper`
DEFAULT_SCHEME = "modern"

# the absorbing paddle's band-pass quality Q (geometry.wavemaker.absorption_q) where a case
# gives none, per scheme: a lower Q absorbs a wider band and lets the paddle wander more. The
# modern scheme at 0.7 sends back 4.1 % of the wave (Q 1: 5.4 %) for 1.4 mm more drift; the
# paper's, whose flume loses level through a run, drifts 14 % of its stroke at 0.7 against
# 9-10 % at 1 (docs/notes/2026-12-validations.md, the absorber's Q)
ABSORBER_Q = {"paper": 1.0, "modern": 0.7}
