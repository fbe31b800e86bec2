"""``python -m worlds HOME`` is ``python -m worlds.show HOME``."""
import sys

from worlds.show import main

sys.exit(main())
