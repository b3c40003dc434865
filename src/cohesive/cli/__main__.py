"""``python -m cohesive.cli``."""
import sys

from cohesive.cli import main

sys.exit(main())
