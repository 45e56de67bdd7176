"""Experiments reproducing chapter 4 of the dissertation."""
