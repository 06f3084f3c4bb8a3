"""The files `jaxcorr optimise` writes (with `--vary` or with `--study`), all computed before the first
is written: the optimised preset, its tables, the history and its figure."""

from ..outputs import write_csv, write_text
from ..plots import save_figure


def write_optimised(args, text, history, fig, tables=()) -> None:
    """Write the outputs of `optimise`, everything computed before: the preset `text` to --out, each
    (path, columns) of `tables` given a path, the `history` columns to --data and `fig` to --plot."""
    write_text(args.out, text)
    written = [args.out]
    for path, columns in tables:
        if path:
            write_csv(path, columns)
            written.append(path)
    if args.data:
        write_csv(args.data, history)
        written.append(args.data)
    if fig is not None:
        save_figure(fig, args.plot)
        written.append(args.plot)
    print("wrote " + ", ".join(written))
