"""`python -m jaxcorr ...`: the same as `jaxcorr ...`."""

import sys

from .cli import main

sys.exit(main())
