"""The problem as solvers see it: matrices, the timing of cranes on shared rails, the
independent evaluator and validator, and the lower bounds."""
