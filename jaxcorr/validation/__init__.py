"""Field validation: the studies that compare the model with corrugation seen on real track and with the
simulations published beside it. Each study is a module with a `run(quick=False, progress=None)`
function returning a [`Study`][jaxcorr.validation.common.Study] (its spectra by year, the paper's statements
with our numbers beside them, and its ablations); `jaxcorr validate` writes them
([`jaxcorr.cli.validate`][jaxcorr.cli.validate]).

- `x2`: the X2 line (A. Johansson and J. C. O. Nielsen, "Rail corrugation growth - influence of powered
  wheelsets with wheel tread irregularities", Wear 262 (2007) 1296-1307).
- `cologne`: the Cologne Egg curve (Z. Wang, Z. Lei, Y. Zhao, Y. Xu, "Rail corrugation characteristics
  of Cologne Egg fastener section in small radius curve", Shock and Vibration 2020).

The study modules are imported only when a study runs."""

import importlib

from .common import Ablation, BandLevels, Statement, Study

STUDIES = ("x2", "cologne")  # the names `jaxcorr validate` accepts, in the order of `all`


def run_study(name: str, quick: bool = False, progress=None) -> Study:
    """Run the study `name` (one of `STUDIES`); quick: a short version (fewer seeds, years or
    iterations, coarser grids) for tests; progress: called as progress(message) at each stage."""
    if name not in STUDIES:
        raise ValueError(f"study = {name!r}: choose one of {', '.join(STUDIES)}")
    return importlib.import_module(f".{name}", __name__).run(quick=quick, progress=progress)


__all__ = ["STUDIES", "Ablation", "BandLevels", "Statement", "Study", "run_study"]
