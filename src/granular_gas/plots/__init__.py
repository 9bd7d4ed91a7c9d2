"""Figures of the paper (and beyond), one function each; no computation here."""
