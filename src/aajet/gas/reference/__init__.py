"""Independent reference solutions used to verify the gas solver (not used by the solver):
the exact Riemann solver, a nonlinear simple wave by characteristics, and quasi-1D nozzle flow.
"""
