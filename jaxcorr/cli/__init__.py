"""The `jaxcorr` command. Sub-commands: `map` and `receptance` ([`maps`][jaxcorr.cli.maps]), `stability`
([`stability`][jaxcorr.cli.stability]), `forecast` ([`forecast`][jaxcorr.cli.forecast]), `reproduce`
([`reproduce`][jaxcorr.cli.reproduce], the Afferrante & Ciavarella 2009 figures), `simulate`
([`simulate`][jaxcorr.cli.simulate], the time-domain model), `sensitivity`, `optimise`, `sweep`
([`design`][jaxcorr.cli.design]) and `validate` ([`validate`][jaxcorr.cli.validate], the field studies). The
parser is [`parser`][jaxcorr.cli.parser]; shared argument handling is [`args`][jaxcorr.cli.args]; the text and
CSV layouts of the results are [`report`][jaxcorr.cli.report].

Every input is checked before anything is computed or written; a usage error prints one line on stderr
and exits with code 2. A command's module is imported only when that command runs, so that
`jaxcorr --help` imports neither the numerical modules of the other commands nor matplotlib."""

import importlib
import sys
from collections.abc import Sequence

from .args import USAGE_ERROR, UsageError, compilation_cache, request_devices
from .guard import preflight
from .parser import build_parser

# command -> (module of this package, function taking the parsed arguments)
COMMANDS = {
    "map": ("maps", "cmd_map"),
    "receptance": ("maps", "cmd_receptance"),
    "stability": ("stability", "cmd_stability"),
    "forecast": ("forecast", "cmd_forecast"),
    "reproduce": ("reproduce", "cmd_reproduce"),
    "simulate": ("simulate", "cmd_simulate"),
    "sensitivity": ("design", "cmd_sensitivity"),
    "optimise": ("design", "cmd_optimise"),
    "sweep": ("design", "cmd_sweep"),
    "validate": ("validate", "cmd_validate"),
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run `jaxcorr` with `argv` (default: the process's arguments); returns the exit code."""
    try:
        args = build_parser().parse_args(argv)
        preflight(args)  # the resource guard, before JAX is imported
        request_devices(getattr(args, "devices", None))
        import jax

        jax.config.update("jax_enable_x64", True)
        compilation_cache(off=args.no_cache)
        module, function = COMMANDS[args.command]
        getattr(importlib.import_module(f".{module}", __name__), function)(args)
    except UsageError as err:
        print(f"jaxcorr: error: {err}", file=sys.stderr)
        return USAGE_ERROR
    return 0


__all__ = ["COMMANDS", "UsageError", "build_parser", "main"]
