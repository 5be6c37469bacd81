"""Physics of DESIGN.md §1 as numba passes over the rows of one rank.

Every pass is in gather form: each owned particle sums over its neighbours itself, in the
order of the cell list, so that results do not depend on the number of ranks or threads.
Passes are pure functions of arrays: they allocate nothing and write only their outputs.
"""
