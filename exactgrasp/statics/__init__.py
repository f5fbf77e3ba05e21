"""Statics: equilibrium (force and moment balance) and stability of stances."""
