"""Figures: each function takes ax=None and returns what it drew."""
