"""Slosh identification: damped-sinusoid fits, the equivalent mechanical model, excitations, synthetic moments."""
