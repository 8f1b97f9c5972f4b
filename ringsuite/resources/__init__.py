"""What long work costs, said before it is spent: the memory budget every large allocation is
checked against (:mod:`ringsuite.resources.memory`) and the one scaling law behind the
progress lines' time estimates (:mod:`ringsuite.resources.eta`); docs/resources.md."""
