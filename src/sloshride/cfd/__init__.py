"""OpenFOAM sloshing cases: writing and running a case, reading and post-processing its output."""
