"""``python -m wmr_asmc.codegen`` (or, in a checkout, ``python -m codegen``)."""

import sys

from wmr_asmc.codegen.command import main

sys.exit(main())
