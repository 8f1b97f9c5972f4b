"""The project's errors cross process boundaries whole (a study's pool worker, the CLI's
forked child): every RingsuiteError subclass pickles back to an equal error with its
fields. MemoryBudgetError did not (its two fields were lost and unpickling raised a
TypeError in the parent: a BrokenProcessPool instead of the refusal's one line)."""

import importlib
import pickle
import pkgutil

import ringsuite
from ringsuite.errors import RingsuiteError


def _subclasses(cls):
    for sub in cls.__subclasses__():
        yield sub
        yield from _subclasses(sub)


def test_every_project_error_pickles_whole():
    for mod in pkgutil.walk_packages(ringsuite.__path__, "ringsuite."):
        if ".cli" not in mod.name and not mod.name.endswith("__main__"):
            importlib.import_module(mod.name)
    from ringsuite.analysis.frf import FRFRangeError
    from ringsuite.resources.memory import MemoryBudgetError
    from ringsuite.study.registry import ParamError

    made = {MemoryBudgetError: MemoryBudgetError("too big", 3e9, 1e9),
            FRFRangeError: FRFRangeError("beyond", "axial"),
            ParamError: ParamError("bad key", "tol")}
    assert set(_subclasses(RingsuiteError)) <= set(made), (
        "a new RingsuiteError subclass: add it here with its fields")
    for err in made.values():
        back = pickle.loads(pickle.dumps(err))
        assert type(back) is type(err) and str(back) == str(err)
        assert vars(back) == vars(err)
