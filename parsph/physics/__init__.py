"""Physics of DESIGN.md §1 as numba passes over the rows of one rank.

Every pass is in gather form: each owned particle sums over its neighbours itself, in the
order of the cell list, so that results do not depend on the number of ranks or threads.
Passes are pure functions of arrays: they allocate nothing and write only their outputs.
"""

# How the neighbour passes (force, eddy viscosity, generalised walls) are compiled: a
# multiply and the add after it may be fused into one instruction (FMA, one rounding instead
# of two). The force pass of the 3-D dam break (dx = 0.04, 1 thread) 32.3 -> 27.7 ms, 1.17
# times faster (the wall pass gains nothing measurable; the eddy-viscosity pass must match
# the force pass's strain sums bit for bit). The sums keep their order, so results stay the
# same on any number of ranks or threads; the last bits differ from an unfused build, as
# they do between CPUs with and without FMA (docs/performance.md).
PAIR_MATH = {"contract"}
