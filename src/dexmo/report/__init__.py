"""Figures of the reproduction: policy graphs (Fig. 6, 7) and gait comparison (Fig. 8)."""
