"""What can be looked at: the paper's figures from this code (`figures`, from `walk_trace`),
plots of episodes, training runs and sweeps (`plots`), one played episode (`play`) and its
self-contained 3D replay (`replay`, meshcat)."""
