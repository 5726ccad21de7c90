"""What a stored case's missing key meant: csph's behaviour before that key existed.

A run folder's case.yaml holds every key of the schema of its day. Reading one written before
a key came, the key's absence means what csph did then, which is not always today's default
(the default of a new key may be a better choice than the old behaviour). Used wherever a
stored run is matched against a case of today (a sweep's restart, the ablation's stored rows).
"""

from __future__ import annotations

import copy

# dotted key -> what csph did before the key existed
BEFORE_KEYS = {
    "sph.shepard_form": "plain",            # eq. (18) in every scheme until the key came
    "sph.paddle_boundary": "same",          # the paddle had the walls' boundary model
    "sph.mdbc_guard": 0.0,                  # mDBC particles had no contact guard
    "geometry.wavemaker.absorption_q": 2.0,  # the absorber's band-pass had Q = 2
}


def with_before_keys(data: dict) -> dict:
    """A copy of a stored case (plain data) with every missing key of BEFORE_KEYS set to what
    it meant; a key whose parent mapping is missing (no wavemaker, say) is left out."""
    out = copy.deepcopy(data)
    for dotted, value in BEFORE_KEYS.items():
        *parents, key = dotted.split(".")
        node = out
        for name in parents:
            node = node.get(name) if isinstance(node, dict) else None
        if isinstance(node, dict) and key not in node:
            node[key] = value
    return out
