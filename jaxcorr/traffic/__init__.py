"""Shipped traffic files for :func:`jaxcorr.evolution.read_traffic` (package data)."""
