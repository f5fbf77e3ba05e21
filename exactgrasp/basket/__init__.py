"""Basket grasps: depth (paper section III, Theorem 1) and drop-off (section V)."""
