"""Time-domain vertical-longitudinal simulation (DESIGN.md §6)."""
