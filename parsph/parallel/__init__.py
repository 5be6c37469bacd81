"""Everything that talks MPI: the communicator, the slab decomposition, halos and
migration. Physics code never imports from here; the step loop calls it between passes."""
