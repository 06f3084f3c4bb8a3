"""Tests run in float64 (DESIGN.md §2); float32 paths are checked with explicit float32 inputs."""

import jax

jax.config.update("jax_enable_x64", True)
