"""Reading small numeric CSV tables (measured receptances, rail profiles): rows of numbers, an optional
header row, '#' comment lines; a ValueError naming the file and line for anything else."""

import csv

import numpy as np


def read_rows(path, n_columns, count_word, columns_help, what):
    """Rows of `n_columns` numbers from `path` as a float array (n_rows, n_columns).

    count_word: the number in words for messages ("three"); columns_help: what the columns are;
    what: what the file is, for the error when it cannot be opened.
    """
    rows = []
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            for k, row in enumerate(csv.reader(fh)):
                if not row or row[0].lstrip().startswith("#"):
                    continue
                try:
                    values = [float(x) for x in row]
                except ValueError:
                    if not rows and k == 0:
                        continue  # header
                    raise ValueError(f"{path}: line {k + 1} is not {count_word} numbers: {row}") from None
                if len(values) != n_columns:
                    raise ValueError(
                        f"{path}: line {k + 1} has {len(values)} columns, expected "
                        f"{n_columns} ({columns_help})"
                    )
                rows.append(values)
    except OSError as err:
        raise ValueError(f"cannot read {what} '{path}': {err.strerror}") from None
    return np.asarray(rows, dtype=float).reshape(-1, n_columns)
