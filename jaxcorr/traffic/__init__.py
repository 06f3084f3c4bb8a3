"""Shipped traffic files for [`jaxcorr.evolution.read_traffic`][jaxcorr.evolution.read_traffic] (package
data)."""
