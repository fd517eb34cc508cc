"""Files in and out: problem files, and exports of sampled trajectories.

The edges of the package; the core never imports from here.
"""
