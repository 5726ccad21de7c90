"""The full state of a run in one file (`output.checkpoint_every`), and `--resume` from it."""

import json

import numpy as np

from ..model.model import Model
from ..output.atomic import atomic_path
from .simulation import Callback, Schedule


class Checkpoint(Callback):
    """The full state every `interval` (model arrays, counters, every callback's state), in one
    file written atomically; `csph run --resume` continues from it. Runs last at an instant, so
    the outputs of that instant are inside the checkpoint."""

    def __init__(self, path, interval: float, callbacks: list):
        self.path = path
        self.schedule = Schedule(interval)
        self.callbacks = callbacks  # the stateful ones, in a fixed order

    def __call__(self, sim) -> None:
        save_checkpoint(self.path, sim.model, self.callbacks)

    def finalize(self, sim) -> None:
        pass


# the layout of the meta record and of the state's rows (model/state.py); a checkpoint of
# another is refused
CHECKPOINT_VERSION = 5


def save_checkpoint(path, model: Model, callbacks: list) -> None:
    meta = {"version": CHECKPOINT_VERSION, "t": model.t, "step": model.step,
            "n_retired": model.n_retired,
            "dt_smallest": model.dt_smallest, "paddle_work": model.paddle_work,
            "n_casualties": model.n_casualties, "casualties": model.casualties,
            "absorber": [float(v) for v in model.paddle_state],
            "callbacks": [cb.state() for cb in callbacks]}
    with atomic_path(path, path.with_name(path.name + ".tmp.npz")) as tmp:
        np.savez(tmp, S=model.S, meta=np.array(json.dumps(meta)))


class CheckpointMismatch(ValueError):
    """A checkpoint that belongs to another case or spacing."""


def load_checkpoint(path, model: Model, callbacks: list) -> None:
    with np.load(path) as data:
        S, meta = data["S"], json.loads(str(data["meta"]))
    if meta.get("version") != CHECKPOINT_VERSION:
        raise CheckpointMismatch(
            f"{path}: a checkpoint of format {meta.get('version', 1)}, written by an older "
            f"csph; allowed: format {CHECKPOINT_VERSION} (run the case again from the start)")
    if S.shape[0] != model.S.shape[0]:
        raise CheckpointMismatch(f"{path}: the checkpoint's state has {S.shape[0]} rows, this "
                                 f"csph's {model.S.shape[0]}: run the case again from the start")
    if S.shape != model.S.shape:
        raise CheckpointMismatch(f"{path}: the checkpoint holds {S.shape[1]} particles, the case "
                         f"{model.S.shape[1]}: it belongs to another case or spacing")
    model.S[:] = S
    model.t, model.step = meta["t"], meta["step"]
    model.n_retired, model.dt_smallest = meta["n_retired"], meta["dt_smallest"]
    model.paddle_work = meta["paddle_work"]
    model.n_casualties = meta["n_casualties"]
    model.casualties = list(meta["casualties"])
    model.paddle_state[:] = meta["absorber"]  # the paddle state (model/paddle_state.py)
    for cb, state in zip(callbacks, meta["callbacks"], strict=True):
        cb.restore(state)
