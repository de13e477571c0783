"""Potential-flow sloshing theory: modes of the cylindrical tank (FEM), first-mode parameters, forced response."""
