"""numba physics: the paper's terms, one function each, over structure-of-arrays float64."""
