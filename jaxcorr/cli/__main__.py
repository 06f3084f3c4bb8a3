"""`python -m jaxcorr.cli ...`: the same as `jaxcorr ...`."""

import sys

from . import main

sys.exit(main())
