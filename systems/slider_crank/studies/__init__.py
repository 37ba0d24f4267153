"""Studies of the slider-crank: the paper's figures from the runs."""
