"""The result types shared by the validation studies. Plain NamedTuples of NumPy arrays and strings (not
pytrees: they hold concrete results for reports, not inputs to differentiate)."""

from typing import NamedTuple

import numpy as np


class BandLevels(NamedTuple):
    """One-third-octave rail roughness by year from one model on one rail.

    model: "time_domain" or "linear"; rail: "" where the study has one rail, else "inner" or "outer";
    bands: band indices k of lambda_k = 0.01 * 10^(k/10) m, shape (n_bands,);
    wavelengths: the band centres lambda_k (m), shape (n_bands,);
    levels: band levels (dB re 1 um), shape (n_years + 1, n_bands), year 0 (the initial roughness) first;
    growth_per_pass: growth exponent per wheelset passage of each band (-; > 0 grows), shape (n_bands,)."""

    model: str
    rail: str
    bands: np.ndarray
    wavelengths: np.ndarray
    levels: np.ndarray
    growth_per_pass: np.ndarray


class Statement(NamedTuple):
    """A statement of the paper and what the model gives: `statement` (the paper's finding, with its
    section or figure), `paper` (its number, as text with units), `ours` (ours, the same way),
    `reproduced`: True, False, or None where the two cannot be compared (say why in `note`)."""

    statement: str
    paper: str
    ours: str
    reproduced: bool | None
    note: str = ""


class Ablation(NamedTuple):
    """The study with one ingredient changed: `ingredient` (what is switched off or replaced),
    `growth_per_pass` in the study's key bands (-, shape (n_key_bands,), the wavelengths of
    `Study.key_wavelengths`), and `note` (what it shows)."""

    ingredient: str
    growth_per_pass: np.ndarray
    note: str = ""


class Study(NamedTuple):
    """The result of one validation study: `name` (as in `jaxcorr.validation.STUDIES`), `title`
    (a line for the figure), `spectra` (every model and rail), `statements` (the comparison with the
    paper), `key_wavelengths` (m, the bands the ablations report), `ablations` (the first row the
    study itself), `marks` (wavelength ranges (lo_m, hi_m, label) the paper names, drawn on the figure)
    and `extra` (further named arrays the command writes to `<study>_extra.npz`)."""

    name: str
    title: str
    spectra: tuple[BandLevels, ...]
    statements: tuple[Statement, ...]
    key_wavelengths: np.ndarray
    ablations: tuple[Ablation, ...]
    marks: tuple[tuple[float, float, str], ...] = ()
    extra: dict | None = None
