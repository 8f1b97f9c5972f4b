"""What long work costs, said before it is spent: the memory budget every large allocation is
checked against (:mod:`ringsuite.resources.memory`) and the one scaling law behind the
progress lines' time estimates (:mod:`ringsuite.resources.eta`), and the files a user asked
for written whole or not at all (:mod:`ringsuite.resources.files`); docs/resources.md."""
